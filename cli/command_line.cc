#include "cli/command_line.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace graspga {

int parse_int_in(const std::string& name, const std::string& value, long lo, long hi) {
  errno = 0;
  char* end = nullptr;
  const long parsed = std::strtol(value.c_str(), &end, 10);
  if (value.empty() || *end != '\0' || errno == ERANGE) {
    throw UsageError(name + ": expected an integer, got '" + value + "'");
  }
  if (parsed < lo || parsed > hi) {
    throw UsageError(name + ": " + value + " is outside [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  }
  return static_cast<int>(parsed);
}

double parse_real_in(const std::string& name, const std::string& value, double lo, double hi) {
  errno = 0;
  char* end = nullptr;
  const double parsed = std::strtod(value.c_str(), &end);
  if (value.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(parsed)) {
    throw UsageError(name + ": expected a number, got '" + value + "'");
  }
  if (parsed < lo || parsed > hi) {
    throw UsageError(name + ": " + value + " is outside [" + format_field_value(lo) + ", " +
                     format_field_value(hi) + "]");
  }
  return parsed;
}

namespace {

/// "  --flag METAVAR" padded to the help column, then the help, wrapped.
std::string help_line(const std::string& left, const std::string& help) {
  constexpr std::size_t kColumn = 28;
  constexpr std::size_t kWidth = 100;
  std::string text = "  " + left;
  std::string line = text.size() + 2 > kColumn ? text + "\n" + std::string(kColumn, ' ')
                                               : text + std::string(kColumn - text.size(), ' ');
  std::size_t line_start = line.rfind('\n') == std::string::npos ? 0 : line.rfind('\n') + 1;
  std::string out;
  std::size_t i = 0;
  bool first = true;
  while (i < help.size()) {
    const std::size_t space = help.find(' ', i);
    const std::string word =
        help.substr(i, space == std::string::npos ? std::string::npos : space - i);
    i = space == std::string::npos ? help.size() : space + 1;
    if (!first && line.size() - line_start + 1 + word.size() > kWidth) {
      out += line + "\n";
      line = std::string(kColumn, ' ');
      line_start = 0;
      first = true;
    }
    line += (first ? "" : " ") + word;
    first = false;
  }
  return out + line + "\n";
}

std::string flag_of(const std::string& field_name) {
  std::string flag = "--" + field_name;
  for (char& c : flag) c = c == '_' ? '-' : c;
  return flag;
}

std::string metavar(const RequestField& field) {
  switch (field.type) {
    case FieldType::kInteger:
      return "N";
    case FieldType::kReal:
      return field.unit.empty() ? "X" : field.unit == "deg" ? "DEG" : "S";
    case FieldType::kChoice: {
      std::string text;
      for (const std::string& choice : field.choices) text += (text.empty() ? "" : "|") + choice;
      return text;
    }
    case FieldType::kText:
      return "NAME";
    case FieldType::kTuples:
      return field.syntax;
  }
  return "VALUE";
}

}  // namespace

CommandLine::CommandLine(unsigned field_use, std::vector<std::string> only)
    : field_use_(field_use), only_(std::move(only)) {}

bool CommandLine::takes(const RequestField& field) const {
  return (field.use & field_use_) != 0 &&
         (only_.empty() || std::find(only_.begin(), only_.end(), field.name) != only_.end());
}

CommandLine& CommandLine::option(std::string flag, std::string metavar, std::string help,
                                 std::function<void(const std::string&)> set) {
  options_.push_back(
      {std::move(flag), "", std::move(metavar), std::move(help), std::move(set), {}});
  return *this;
}

CommandLine& CommandLine::flag(std::string flag, std::string short_flag, std::string help,
                               std::function<void()> set) {
  options_.push_back(
      {std::move(flag), std::move(short_flag), "", std::move(help), {}, std::move(set)});
  return *this;
}

const CommandLine::Option* CommandLine::find(const std::string& flag) const {
  for (const Option& option : options_) {
    if (option.flag == flag || (!option.short_flag.empty() && option.short_flag == flag)) {
      return &option;
    }
  }
  return nullptr;
}

void CommandLine::parse(const std::vector<std::string>& arguments,
                        PlanParameters& parameters) const {
  for (std::size_t i = 0; i < arguments.size(); ++i) {
    std::string name = arguments[i];
    std::string value;
    bool has_value = false;
    if (const auto eq = name.find('='); name.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      has_value = true;
    }
    const Option* option = find(name);
    const RequestField* field = nullptr;
    if (option == nullptr && name.rfind("--", 0) == 0) {
      field = find_request_field(name);
      // Only spelled as a flag ("--top-k", not "--top_k"), and only the fields this program takes.
      if (field != nullptr && (!takes(*field) || name.find('_') != std::string::npos)) {
        field = nullptr;
      }
    }
    if (option == nullptr && field == nullptr) {
      throw UsageError("unknown argument '" + name + "' (see --help)");
    }
    if (option != nullptr && option->set_flag) {
      if (has_value) throw UsageError(name + ": takes no value");
      option->set_flag();
      continue;
    }
    if (!has_value) {
      if (i + 1 >= arguments.size()) throw UsageError(name + ": missing value");
      value = arguments[++i];
    }
    try {
      if (option != nullptr) {
        option->set(value);
      } else {
        FieldValue parsed = parse_field_text(*field, value);
        if (field->type == FieldType::kTuples) {  // a repeated flag adds a tuple
          RealTuples tuples = std::get<RealTuples>(field->get(parameters));
          for (auto& tuple : std::get<RealTuples>(parsed)) tuples.push_back(std::move(tuple));
          parsed = std::move(tuples);
        }
        set_field(parameters, *field, std::move(parsed));
      }
    } catch (const UsageError&) {
      throw;
    } catch (const FieldError& error) {
      throw UsageError(name + ": " + error.detail());
    } catch (const std::invalid_argument& error) {
      throw UsageError(name + ": " + error.what());
    }
  }
  try {
    validate_plan_parameters(parameters);  // the limits set together
  } catch (const FieldError& error) {
    throw UsageError(flag_of(error.field()) + ": " + error.detail());
  }
}

std::string CommandLine::own_options_help() const {
  std::string text;
  for (const Option& option : options_) {
    std::string left = option.flag + (option.metavar.empty() ? "" : " " + option.metavar);
    if (!option.short_flag.empty()) left += ", " + option.short_flag;
    text += help_line(left, option.help);
  }
  return text;
}

std::string CommandLine::request_fields_help() const {
  std::string text;
  const PlanParameters defaults;
  for (const RequestField& field : request_fields()) {
    if (!takes(field)) continue;
    std::string help = field.help + " (default " + format_field_value(field.get(defaults));
    if (field.type != FieldType::kChoice && field.type != FieldType::kTuples) {
      help += "; " + field.range_text();
    }
    if (field.type == FieldType::kTuples) help += field.max_items == 1 ? "" : "; repeatable";
    if (!field.unit.empty()) help += " " + field.unit;
    help += ")";
    for (const std::string& alias : field.aliases) {
      std::string flag = "--" + alias;
      for (char& c : flag) c = c == '_' ? '-' : c;
      help += (&alias == &field.aliases.front() ? "; also " : ", ") + flag;
    }
    text += help_line(field.flag() + " " + metavar(field), help);
  }
  return text;
}

}  // namespace graspga
