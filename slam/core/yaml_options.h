#pragma once
// Loading a stage's options struct from a YAML map, with the errors every loader gives: an
// unreadable file, a file that is not a map, an unknown key, a bad value, and invalid values
// (validate()), each as core::InputError naming the file (and the key).
//
//   YAML::Node root = core::loadYamlMap(path, "TrackOptions");
//   core::applyYamlFields(path, root, setters(), "TrackOptions", options);
//   core::validateLoaded(path, options);
#include <yaml-cpp/yaml.h>

#include <string>

#include "slam/core/error.h"

namespace tessera::core {

/// The file's root node: a map, or a null node for an empty file. `what` names the struct in
/// the "expected a map of <what> fields" message.
YAML::Node loadYamlMap(const std::string& path, const std::string& what);

/// Applies every key of `map` with `setters` (a map from key to a callable (Options&, const
/// YAML::Node&)). A null `map` changes nothing.
template <class Options, class Setters>
void applyYamlFields(const std::string& path, const YAML::Node& map, const Setters& setters,
                     const std::string& what, Options& options) {
  if (!map || map.IsNull()) return;
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    const auto it = setters.find(key);
    if (it == setters.end()) throw InputError(path, "unknown " + what + " field '" + key + "'");
    try {
      it->second(options, kv.second);
    } catch (const YAML::Exception& e) {
      throw InputError(path, "bad value for '" + key + "': " + e.what());
    }
  }
}

/// options.validate(), its core::ParameterError reported against the file it was loaded from.
template <class Options>
void validateLoaded(const std::string& path, const Options& options) {
  try {
    options.validate();
  } catch (const ParameterError& e) {
    throw InputError(path, e.what());
  }
}

}  // namespace tessera::core
