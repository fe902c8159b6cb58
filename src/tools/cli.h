// Small helpers shared by the `tsa` subcommands: option parsing and JSON output.
// Every subcommand is `int RunXxxCommand(const CommandLine&)` declared in commands.h.
#pragma once

#include <map>
#include <ostream>
#include <set>
#include <string>
#include <vector>

namespace tsa {
namespace cli {

/// Parsed `--name value` options, `--flag` switches and positional arguments of one subcommand.
/// Errors (unknown option, missing value, bad number) throw std::invalid_argument with the option's name.
class CommandLine {
 public:
  /// `args` are the words after the subcommand; `flags` names the options that take no value.
  CommandLine(std::string command, const std::vector<std::string>& args, std::set<std::string> flags);

  const std::string& command() const { return command_; }
  bool Has(const std::string& name) const;
  /// The option's value; throws when it is missing.
  std::string String(const std::string& name) const;
  std::string String(const std::string& name, const std::string& fallback) const;
  /// The option's value as a finite number; throws when missing or not a number.
  double Number(const std::string& name) const;
  double Number(const std::string& name, double fallback) const;
  /// The option's value as a non-negative integer.
  long long Integer(const std::string& name, long long fallback) const;
  const std::vector<std::string>& positional() const { return positional_; }
  /// Throws when an option outside `known` (values or flags) was given.
  void RejectUnknown(const std::set<std::string>& known) const;

 private:
  std::string command_;
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_given_;
  std::vector<std::string> positional_;
};

/// The package's config file `name` (e.g. "vehicle_666.yaml"), the default of --vehicle, --db and --modes:
/// in $TSA_CONFIG_DIR when set; else in the share directory of the install space the tool runs from
/// (<prefix>/share/terrain_speed_arbiter/config beside <prefix>/lib/terrain_speed_arbiter/tsa); else in the
/// source tree it was built from (a devel space).
std::string DefaultConfigFile(const std::string& name);

/// Minimal JSON writer: objects, arrays, numbers (non-finite as null), strings, booleans.
class JsonWriter {
 public:
  explicit JsonWriter(std::ostream& out) : out_(out) {}
  JsonWriter& BeginObject();
  JsonWriter& EndObject();
  JsonWriter& BeginArray();
  JsonWriter& EndArray();
  JsonWriter& Key(const std::string& key);
  JsonWriter& Value(double value);
  JsonWriter& Value(long long value);
  JsonWriter& Value(int value) { return Value(static_cast<long long>(value)); }
  JsonWriter& Value(std::size_t value) { return Value(static_cast<long long>(value)); }
  JsonWriter& Value(bool value);
  JsonWriter& Value(const std::string& value);
  JsonWriter& Value(const char* value) { return Value(std::string(value)); }
  JsonWriter& Null();
  /// Key followed by value, for brevity.
  template <typename T>
  JsonWriter& Field(const std::string& key, const T& value) {
    Key(key);
    return Value(value);
  }
  JsonWriter& NumberArray(const std::vector<double>& values);

 private:
  void BeforeValue();
  std::ostream& out_;
  std::vector<bool> first_in_scope_;
  bool after_key_ = false;
};

/// Quotes and escapes a string for JSON.
std::string JsonQuote(const std::string& text);

}  // namespace cli
}  // namespace tsa
