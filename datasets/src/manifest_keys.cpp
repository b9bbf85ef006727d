#include "manifest_keys.hpp"

#include <array>
#include <string>

#include "wingrock/datasets/manifest_import.hpp"

namespace wingrock::datasets::detail {

namespace {
using T = ManifestKeyType;
constexpr std::array kKeys = {
    ManifestKey{"", "campaign", T::table, "", "no", "", "all", "", "Description and provenance of the campaign."},
    ManifestKey{"", "reference", T::table, "", "yes", "", "all", "",
                "Reference lengths, area, flow and rig conditions shared by every record (a record may override "
                "any of them)."},
    ManifestKey{"", "record", T::table_array, "", "yes", "", "all", "at least one",
                "One [[record]] table per CSV file."},

    ManifestKey{"campaign", "description", T::string, "", "no", "", "all", "", "Free text stored with the campaign."},
    ManifestKey{"campaign", "source", T::string, "experiment", "no", "", "all", "",
                "Where the data come from: experiment, cfd, synthetic, ... (provenance of every record)."},
    ManifestKey{"campaign", "citation", T::string, "", "no", "", "all", "",
                "Citation of the experiment or computation (provenance of every record unless it gives its own)."},

    ManifestKey{"reference", "span", T::number, "", "yes", "m", "all", "> 0",
                "Span b: rolling-moment reference length, also in p_hat = p b / (2 V)."},
    ManifestKey{"reference", "area", T::number, "", "yes", "m^2", "all", "> 0", "Reference area S."},
    ManifestKey{"reference", "chord", T::number, "", "no", "m", "all", "> 0", "Reference chord (of the Reynolds number)."},
    ManifestKey{"reference", "density", T::number, "", "yes", "kg/m^3", "all", "> 0", "Air density rho."},
    ManifestKey{"reference", "speed", T::number, "", "yes", "m/s", "all", "> 0", "Free-stream speed V."},
    ManifestKey{"reference", "inertia", T::number, "", "when any record is free (here or in the record)", "kg m^2",
                "all", "> 0", "Roll moment of inertia Ixx of the rig."},
    ManifestKey{"reference", "mach", T::number, "", "no", "", "all", "> 0", "Mach number."},
    ManifestKey{"reference", "reynolds", T::number, "", "no", "", "all", "> 0", "Reynolds number (based on the chord)."},
    ManifestKey{"reference", "inertia_nondim", T::number, "", "no", "", "all", "> 0",
                "Non-dimensional inertia I* = Ixx / (rho S (b/2)^3)."},

    ManifestKey{"record", "kind", T::string, "", "yes", "", "all", "one of static, forced, rotary, free",
                "Record kind; decides the required CSV columns (static: phi, Cl; forced and free: t, phi, Cl; "
                "rotary: omega, Cl)."},
    ManifestKey{"record", "file", T::string, "", "yes", "", "all", "an existing CSV file",
                "CSV file of the record, relative to the manifest."},
    ManifestKey{"record", "name", T::string, "stem of file", "no", "", "all",
                "unique; letters, digits, '_', '-', '.'", "Record name in the campaign."},
    ManifestKey{"record", "alpha_deg", T::number, "", "yes", "deg", "all", "finite", "Sting pitch angle alpha."},
    ManifestKey{"record", "phi0_deg", T::number, "", "yes", "deg", "forced", "finite",
                "Mean roll angle phi0 of phi(t) = phi0 + amplitude sin(2 pi f t)."},
    ManifestKey{"record", "amplitude_deg", T::number, "", "yes", "deg", "forced", "> 0", "Roll amplitude."},
    ManifestKey{"record", "frequency_hz", T::number, "", "yes", "Hz", "forced", "> 0", "Oscillation frequency f."},
    ManifestKey{"record", "speed", T::number, "reference.speed", "no", "m/s", "all", "> 0", "Overrides reference.speed."},
    ManifestKey{"record", "density", T::number, "reference.density", "no", "kg/m^3", "all", "> 0",
                "Overrides reference.density."},
    ManifestKey{"record", "span", T::number, "reference.span", "no", "m", "all", "> 0", "Overrides reference.span."},
    ManifestKey{"record", "area", T::number, "reference.area", "no", "m^2", "all", "> 0", "Overrides reference.area."},
    ManifestKey{"record", "chord", T::number, "reference.chord", "no", "m", "all", "> 0", "Overrides reference.chord."},
    ManifestKey{"record", "inertia", T::number, "reference.inertia", "no", "kg m^2", "all", "> 0",
                "Overrides reference.inertia."},
    ManifestKey{"record", "mach", T::number, "reference.mach", "no", "", "all", "> 0", "Overrides reference.mach."},
    ManifestKey{"record", "reynolds", T::number, "reference.reynolds", "no", "", "all", "> 0",
                "Overrides reference.reynolds."},
    ManifestKey{"record", "inertia_nondim", T::number, "reference.inertia_nondim", "no", "", "all", "> 0",
                "Overrides reference.inertia_nondim."},
    ManifestKey{"record", "source", T::string, "campaign.source", "no", "", "all", "", "Overrides campaign.source."},
    ManifestKey{"record", "citation", T::string, "campaign.citation", "no", "", "all", "",
                "Overrides campaign.citation."},
    ManifestKey{"record", "units", T::string_table, "", "no", "", "all", "keys are CSV columns other than t, phi, p, omega",
                "Units of extra CSV columns, e.g. `units = { theta = \"rad\" }`; an extra column without one is a "
                "coefficient (unit \"1\")."},
};

std::string cell(std::string_view s) {
  std::string out;
  for (char ch : s) out += ch == '|' ? std::string("\\|") : std::string(1, ch);
  return out;
}

std::string code(std::string_view s) {
  std::string out;
  if (!s.empty()) out.append("`").append(s).append("`");
  return out;
}
}  // namespace

std::string_view to_string(ManifestKeyType type) {
  switch (type) {
    case T::string: return "string";
    case T::number: return "number";
    case T::table: return "table";
    case T::table_array: return "array of tables";
    case T::string_table: return "table of strings";
  }
  return "?";
}

std::span<const ManifestKey> manifest_keys() { return kKeys; }

const ManifestKey* find_manifest_key(std::string_view section, std::string_view key) {
  for (const auto& k : kKeys)
    if (k.section == section && k.key == key) return &k;
  return nullptr;
}

bool applies_to(const ManifestKey& spec, std::string_view kind) {
  if (spec.kinds == "all") return true;
  std::string_view list = spec.kinds;
  while (!list.empty()) {
    const auto comma = list.find(',');
    std::string_view item = list.substr(0, comma);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    if (item == kind) return true;
    if (comma == std::string_view::npos) break;
    list.remove_prefix(comma + 1);
  }
  return false;
}

}  // namespace wingrock::datasets::detail

namespace wingrock::datasets {

std::string manifest_reference_markdown() {
  std::string out = "<!-- generated by wingrock::datasets::manifest_reference_markdown(); do not edit -->\n";
  const char* sections[] = {"", "campaign", "reference", "record"};
  const char* titles[] = {"Top level", "[campaign]", "[reference]", "[[record]] (one table per CSV file)"};
  for (std::size_t s = 0; s < std::size(sections); ++s) {
    out.append("\n### ").append(titles[s]).append("\n\n");
    out += "| key | type | required | default | unit | kinds | constraint | meaning |\n";
    out += "|---|---|---|---|---|---|---|---|\n";
    for (const auto& k : detail::manifest_keys()) {
      if (k.section != sections[s]) continue;
      out.append("| ").append(detail::code(k.key)).append(" | ").append(detail::to_string(k.type)).append(" | ");
      out.append(detail::cell(k.required)).append(" | ").append(detail::code(k.default_text)).append(" | ");
      out.append(detail::cell(k.unit)).append(" | ").append(detail::cell(k.kinds)).append(" | ");
      out.append(detail::cell(k.constraint)).append(" | ").append(detail::cell(k.help)).append(" |\n");
    }
  }
  return out;
}

}  // namespace wingrock::datasets
