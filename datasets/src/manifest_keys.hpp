#pragma once
// The one declaration of every manifest key: import_manifest validates against it (unknown keys are
// errors, defaults come from here) and manifest_reference_markdown() prints it.

#include <span>
#include <string_view>

namespace wingrock::datasets::detail {

enum class ManifestKeyType { string, number, table, table_array, string_table };

std::string_view to_string(ManifestKeyType type);

struct ManifestKey {
  std::string_view section;       // "" top level, "campaign", "reference", "record"
  std::string_view key;
  ManifestKeyType type;
  std::string_view default_text;  // empty: no default
  std::string_view required;      // "yes", "no" or the condition under which it is required
  std::string_view unit;
  std::string_view kinds;         // record kinds the key applies to: "all" or a comma-separated list
  std::string_view constraint;
  std::string_view help;
};

std::span<const ManifestKey> manifest_keys();
// nullptr when (section, key) is not declared.
const ManifestKey* find_manifest_key(std::string_view section, std::string_view key);
bool applies_to(const ManifestKey& spec, std::string_view kind);

}  // namespace wingrock::datasets::detail
