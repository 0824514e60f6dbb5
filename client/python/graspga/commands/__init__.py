"""The subcommands of the ``graspga`` command line, by what they work on; :mod:`graspga.cli`
builds the parser from them and runs one. Each ``cmd_*`` takes the parsed arguments and returns
the exit code (graspga.errors)."""
