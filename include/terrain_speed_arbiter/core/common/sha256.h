// SHA-256 (FIPS 180-4) of bytes, and of a YAML document in a canonical form, so a database can name
// the exact vehicle parameters it was built for whatever the key order, comments or number spelling.
#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

namespace tsa {

/// Lower-case hex SHA-256 digest (64 characters) of `bytes`.
std::string Sha256Hex(const std::string& bytes);

/// Canonical text of a YAML node: maps with keys sorted, sequences in order, scalars that parse as
/// numbers written as %.17g (so 1200, 1200.0 and 1.2e3 agree), other scalars verbatim; comments and
/// formatting dropped. Throws std::invalid_argument on a node kind it cannot render (undefined).
std::string CanonicalYaml(const YAML::Node& node);

/// Sha256Hex(CanonicalYaml(node)).
std::string CanonicalYamlSha256(const YAML::Node& node);

}  // namespace tsa
