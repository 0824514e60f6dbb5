#pragma once
/// @file
/// The command lines of graspga-offline, graspga-request and graspga-server: the request fields
/// a program takes come from the table (core/request/plan_parameters.h), with their flags, aliases,
/// validation and help; each program adds options of its own.

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/request/plan_parameters.h"

namespace graspga {

/// A bad command line; the message names the argument. Programs exit with status 2.
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// An integer option value within [lo, hi] (lo and hi must fit an int).
/// @throws UsageError "NAME: expected an integer, got 'VALUE'" or "NAME: VALUE is outside [LO,
/// HI]".
int parse_int_in(const std::string& name, const std::string& value, long lo, long hi);

/// A finite number within [lo, hi].
/// @throws UsageError "NAME: expected a number, got 'VALUE'" or "NAME: VALUE is outside [LO, HI]".
double parse_real_in(const std::string& name, const std::string& value, double lo, double hi);

/// The options of one program. Values come as `--name value` or `--name=value`.
class CommandLine {
 public:
  /// Takes the request fields whose use includes `field_use` (0: none); with `only`, just the
  /// fields of those names among them.
  explicit CommandLine(unsigned field_use, std::vector<std::string> only = {});

  /// An option with a value. `set` may throw UsageError, or std::invalid_argument, whose
  /// message then gets the flag put before it.
  CommandLine& option(std::string flag, std::string metavar, std::string help,
                      std::function<void(const std::string&)> set);
  /// An option without a value; `short_flag` may be empty.
  CommandLine& flag(std::string flag, std::string short_flag, std::string help,
                    std::function<void()> set);

  /// Parses `arguments` (argv[0] excluded); request fields go into `parameters`.
  /// @throws UsageError naming the argument: unknown, missing value, bad value.
  void parse(const std::vector<std::string>& arguments, PlanParameters& parameters) const;

  /// The --help lines of the program's own options.
  std::string own_options_help() const;
  /// The --help lines of the request fields, with their ranges and defaults.
  std::string request_fields_help() const;

 private:
  struct Option {
    std::string flag, short_flag, metavar, help;
    std::function<void(const std::string&)> set;  ///< Empty for flags without a value.
    std::function<void()> set_flag;
  };
  const Option* find(const std::string& flag) const;

  bool takes(const RequestField& field) const;

  unsigned field_use_;
  std::vector<std::string> only_;
  std::vector<Option> options_;
};

}  // namespace graspga
