#include "cli.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace tsa {
namespace cli {

CommandLine::CommandLine(std::string command, const std::vector<std::string>& args, std::set<std::string> flags)
    : command_(std::move(command)) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& word = args[i];
    if (word.size() > 2 && word.compare(0, 2, "--") == 0) {
      std::string name = word.substr(2);
      std::string value;
      bool has_inline_value = false;
      const auto equals = name.find('=');
      if (equals != std::string::npos) {
        value = name.substr(equals + 1);
        name = name.substr(0, equals);
        has_inline_value = true;
      }
      if (flags.count(name) != 0) {
        if (has_inline_value) throw std::invalid_argument("--" + name + " takes no value");
        flags_given_.insert(name);
        continue;
      }
      if (!has_inline_value) {
        if (i + 1 >= args.size()) throw std::invalid_argument("--" + name + ": expected a value, got none");
        value = args[++i];
      }
      if (values_.count(name) != 0) throw std::invalid_argument("--" + name + " given twice");
      values_[name] = value;
    } else {
      positional_.push_back(word);
    }
  }
}

bool CommandLine::Has(const std::string& name) const {
  return values_.count(name) != 0 || flags_given_.count(name) != 0;
}

std::string CommandLine::String(const std::string& name) const {
  const auto found = values_.find(name);
  if (found == values_.end()) throw std::invalid_argument(command_ + ": --" + name + " is required");
  return found->second;
}

std::string CommandLine::String(const std::string& name, const std::string& fallback) const {
  const auto found = values_.find(name);
  return found == values_.end() ? fallback : found->second;
}

double CommandLine::Number(const std::string& name) const {
  const std::string text = String(name);
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(value)) {
    throw std::invalid_argument(command_ + ": --" + name + ": expected a finite number, got '" + text + "'");
  }
  return value;
}

double CommandLine::Number(const std::string& name, double fallback) const {
  return values_.count(name) != 0 ? Number(name) : fallback;
}

long long CommandLine::Integer(const std::string& name, long long fallback) const {
  if (values_.count(name) == 0) return fallback;
  const std::string text = String(name);
  errno = 0;
  char* end = nullptr;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || value < 0) {
    throw std::invalid_argument(command_ + ": --" + name + ": expected a non-negative integer, got '" + text + "'");
  }
  return value;
}

void CommandLine::RejectUnknown(const std::set<std::string>& known) const {
  for (const auto& entry : values_) {
    if (known.count(entry.first) == 0) throw std::invalid_argument(command_ + ": unknown option --" + entry.first);
  }
  for (const auto& flag : flags_given_) {
    if (known.count(flag) == 0) throw std::invalid_argument(command_ + ": unknown option --" + flag);
  }
}

std::string JsonQuote(const std::string& text) {
  std::string quoted = "\"";
  for (const char c : text) {
    switch (c) {
      case '"': quoted += "\\\""; break;
      case '\\': quoted += "\\\\"; break;
      case '\n': quoted += "\\n"; break;
      case '\t': quoted += "\\t"; break;
      case '\r': quoted += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buffer[8];
          std::snprintf(buffer, sizeof buffer, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          quoted += buffer;
        } else {
          quoted += c;
        }
    }
  }
  return quoted + "\"";
}

void JsonWriter::BeforeValue() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (!first_in_scope_.empty()) {
    if (!first_in_scope_.back()) out_ << ",";
    first_in_scope_.back() = false;
  }
}

JsonWriter& JsonWriter::BeginObject() {
  BeforeValue();
  out_ << "{";
  first_in_scope_.push_back(true);
  return *this;
}

JsonWriter& JsonWriter::EndObject() {
  first_in_scope_.pop_back();
  out_ << "}";
  if (first_in_scope_.empty()) out_ << "\n";
  return *this;
}

JsonWriter& JsonWriter::BeginArray() {
  BeforeValue();
  out_ << "[";
  first_in_scope_.push_back(true);
  return *this;
}

JsonWriter& JsonWriter::EndArray() {
  first_in_scope_.pop_back();
  out_ << "]";
  if (first_in_scope_.empty()) out_ << "\n";
  return *this;
}

JsonWriter& JsonWriter::Key(const std::string& key) {
  BeforeValue();
  out_ << JsonQuote(key) << ":";
  after_key_ = true;
  return *this;
}

JsonWriter& JsonWriter::Value(double value) {
  BeforeValue();
  if (!std::isfinite(value)) {
    out_ << "null";
  } else {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.12g", value);
    out_ << buffer;
  }
  return *this;
}

JsonWriter& JsonWriter::Value(long long value) {
  BeforeValue();
  out_ << value;
  return *this;
}

JsonWriter& JsonWriter::Value(bool value) {
  BeforeValue();
  out_ << (value ? "true" : "false");
  return *this;
}

JsonWriter& JsonWriter::Value(const std::string& value) {
  BeforeValue();
  out_ << JsonQuote(value);
  return *this;
}

JsonWriter& JsonWriter::Null() {
  BeforeValue();
  out_ << "null";
  return *this;
}

JsonWriter& JsonWriter::NumberArray(const std::vector<double>& values) {
  BeginArray();
  for (const double v : values) Value(v);
  return EndArray();
}

std::string DefaultConfigFile(const std::string& name) {
  namespace fs = std::filesystem;
  if (const char* dir = std::getenv("TSA_CONFIG_DIR"); dir != nullptr && *dir != '\0') return (fs::path(dir) / name).string();
  std::error_code error;
  const fs::path exe = fs::canonical("/proc/self/exe", error);
  if (!error) {
    const fs::path share = exe.parent_path().parent_path().parent_path() / "share" / "terrain_speed_arbiter" / "config" / name;
    if (fs::exists(share, error)) return share.string();
  }
  return (fs::path(TSA_SOURCE_DIR_FOR_TOOLS) / "config" / name).string();
}

}  // namespace cli
}  // namespace tsa
