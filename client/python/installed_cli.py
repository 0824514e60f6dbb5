#!/usr/bin/python3
"""The ``graspga`` command of an installed tree (``cmake --install``, the .deb): runs the
package installed in <prefix>/lib/python3/dist-packages, beside this script's bin/."""

import os
import sys

package_parent = os.path.realpath(
    os.path.join(os.path.dirname(os.path.realpath(__file__)), os.pardir, "lib", "python3", "dist-packages")
)
# Under /usr it is on the path already; under another prefix it comes first.
if package_parent not in (os.path.realpath(p) for p in sys.path if p):
    sys.path.insert(0, package_parent)

from graspga.cli import main  # noqa: E402

sys.exit(main())
