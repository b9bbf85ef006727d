// Manifest import: a manifest with CSV files becomes the expected campaign (degrees converted, reference
// values inherited or overridden, default names, units, extra columns kept); the resolved manifest
// re-imports to the same campaign; every malformed input is an ImportError naming file and line; the
// key reference in docs/campaign-format.md is the generated one.

#include "wingrock/datasets/manifest_import.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

namespace fs = std::filesystem;
using namespace wingrock::datasets;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

fs::path fresh_directory(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("wingrock_manifest_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write_text(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// The manifest of issue 3 plus one record of each other kind.
const char* const kManifest = R"(# test campaign
[campaign]
description = "delta 80, tunnel"
citation = "Test et al. 2026"

[reference]
span = 0.3875       # m
area = 0.211        # m^2
chord = 1.090       # m
density = 1.225     # kg/m^3
speed = 25.0        # m/s
inertia = 0.04396848

[[record]]
kind = "forced"
file = "forced_a25_f1_A5.csv"
alpha_deg = 25.0
phi0_deg = 0.0
amplitude_deg = 5.0
frequency_hz = 1.0

[[record]]
kind = "static"
file = "static_a25.csv"
name = "sweep25"
alpha_deg = 25
speed = 30.0
units = { Cm_raw = "N m" }

[[record]]
kind = "rotary"
file = "rotary_a30.csv"
alpha_deg = 30.0
source = "cfd"
citation = "own run"

[[record]]
kind = "free"
file = "free_a30.csv"
alpha_deg = 30.0
mach = 0.07
)";

const char* const kForcedCsv = "# t in s, phi in rad\n"
                               "t,phi,Cl\n"
                               "0.0, 0.0, 0.001\n"
                               "\n"
                               "0.01,  0.00314, -2.5e-3\r\n"
                               "  0.02 ,0.00627,+0.004\n";
const char* const kStaticCsv = "phi,Cl,Cm_raw,Cn\n-0.1,0.01,1,2\n0,0,1,2\n0.1,-0.01,1,2\n";
const char* const kRotaryCsv = "omega,Cl\n-1,0.002\n1,-0.002\n";
const char* const kFreeCsv = "t,phi,p,Cl\n0,0.1,0,0\n0.1,0.1,0.2,0.001\n0.2,0.12,0.1,0.002\n";

void write_campaign_files(const fs::path& dir, const std::string& manifest = kManifest) {
  write_text(dir / "manifest.toml", manifest);
  write_text(dir / "forced_a25_f1_A5.csv", kForcedCsv);
  write_text(dir / "static_a25.csv", kStaticCsv);
  write_text(dir / "rotary_a30.csv", kRotaryCsv);
  write_text(dir / "free_a30.csv", kFreeCsv);
}

// The ImportError of importing `manifest` (with the standard CSV files, some replaced by `csv`).
ImportError import_error(const std::string& name, const std::string& manifest,
                         const std::map<std::string, std::string>& csv = {}) {
  const fs::path dir = fresh_directory(name);
  write_campaign_files(dir, manifest);
  for (const auto& [file, text] : csv) write_text(dir / file, text);
  try {
    (void)import_manifest(dir / "manifest.toml");
  } catch (const ImportError& e) {
    return e;
  }
  ADD_FAILURE() << name << ": no ImportError";
  return ImportError("", 0, "");
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// Line number of the `occurrence`-th line containing `fragment` (-1 if none).
int line_containing(const std::string& text, const std::string& fragment, int occurrence = 1) {
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (line.find(fragment) != std::string::npos && --occurrence == 0) return n;
  return -1;
}

#define EXPECT_CONTAINS(text, fragment) \
  EXPECT_NE(std::string(text).find(fragment), std::string::npos) << "'" << (text) << "' lacks '" << (fragment) << "'"

}  // namespace

TEST(ManifestImport, ReadsEveryKind) {
  const fs::path dir = fresh_directory("ok");
  write_campaign_files(dir);
  const Campaign c = import_manifest(dir / "manifest.toml");
  EXPECT_EQ(c.description, "delta 80, tunnel");
  EXPECT_EQ(c.source, "experiment");  // default of campaign.source
  EXPECT_EQ(c.citation, "Test et al. 2026");
  ASSERT_EQ(c.records.size(), 4u);

  const Record& forced = c.records[0];
  EXPECT_EQ(forced.name, "forced_a25_f1_A5");  // default name: the file stem
  EXPECT_EQ(forced.kind, RecordKind::forced);
  EXPECT_DOUBLE_EQ(forced.conditions.alpha, 25.0 * kDeg);  // 1 ulp-level: degrees converted once
  EXPECT_EQ(forced.conditions.span, 0.3875);
  EXPECT_EQ(forced.conditions.speed, 25.0);
  EXPECT_EQ(forced.conditions.inertia, 0.04396848);
  EXPECT_TRUE(std::isnan(forced.conditions.mach));
  ASSERT_TRUE(forced.forced.has_value());
  EXPECT_EQ(forced.forced->phi0, 0.0);
  EXPECT_DOUBLE_EQ(forced.forced->amplitude, 5.0 * kDeg);
  EXPECT_EQ(forced.forced->frequency, 1.0);
  ASSERT_EQ(forced.size(), 3u);  // comment, blank line, CRLF, whitespace and '+' handled
  EXPECT_EQ(forced.column("t"), (std::vector<double>{0.0, 0.01, 0.02}));
  EXPECT_EQ(forced.column("Cl"), (std::vector<double>{0.001, -2.5e-3, 0.004}));
  EXPECT_EQ(forced.columns[0].unit, "s");
  EXPECT_EQ(forced.columns[1].unit, "rad");
  EXPECT_EQ(forced.columns[2].unit, "1");
  EXPECT_EQ(forced.provenance.source, "experiment");
  EXPECT_EQ(forced.provenance.citation, "Test et al. 2026");
  EXPECT_EQ(forced.provenance.original_file, "forced_a25_f1_A5.csv");

  const Record& sweep = c.records[1];
  EXPECT_EQ(sweep.name, "sweep25");
  EXPECT_EQ(sweep.conditions.speed, 30.0);  // per-record override
  EXPECT_EQ(sweep.conditions.density, 1.225);
  EXPECT_FALSE(sweep.forced.has_value());
  ASSERT_EQ(sweep.columns.size(), 4u);  // extra columns kept, in file order
  EXPECT_EQ(sweep.columns[2].name, "Cm_raw");
  EXPECT_EQ(sweep.columns[2].unit, "N m");
  EXPECT_EQ(sweep.columns[3].name, "Cn");
  EXPECT_EQ(sweep.columns[3].unit, "1");

  const Record& rotary = c.records[2];
  EXPECT_EQ(rotary.kind, RecordKind::rotary);
  EXPECT_EQ(rotary.columns[0].unit, "rad/s");
  EXPECT_EQ(rotary.provenance.source, "cfd");
  EXPECT_EQ(rotary.provenance.citation, "own run");

  const Record& free = c.records[3];
  EXPECT_EQ(free.kind, RecordKind::free);
  EXPECT_EQ(free.conditions.mach, 0.07);
  EXPECT_EQ(free.column("p")[1], 0.2);
  EXPECT_EQ(free.columns[2].unit, "rad/s");
  EXPECT_CONTAINS(c.manifest_toml, "name = \"forced_a25_f1_A5\"");
}

TEST(ManifestImport, ResolvedManifestReimportsToTheSameCampaign) {
  const fs::path dir = fresh_directory("resolved");
  write_campaign_files(dir);
  const Campaign first = import_manifest(dir / "manifest.toml");
  write_text(dir / "resolved.toml", first.manifest_toml);
  const Campaign second = import_manifest(dir / "resolved.toml");
  ASSERT_EQ(second.records.size(), first.records.size());
  EXPECT_EQ(second.description, first.description);
  for (std::size_t i = 0; i < first.records.size(); ++i) {
    const Record& a = first.records[i];
    const Record& b = second.records[i];
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(b.kind, a.kind);
    EXPECT_EQ(b.conditions.alpha, a.conditions.alpha);  // shortest round-trip printing: exact
    EXPECT_EQ(b.conditions.speed, a.conditions.speed);
    EXPECT_EQ(b.conditions.inertia, a.conditions.inertia);
    EXPECT_EQ(b.forced.has_value(), a.forced.has_value());
    if (a.forced) EXPECT_EQ(b.forced->amplitude, a.forced->amplitude);
    EXPECT_EQ(b.provenance.citation, a.provenance.citation);
    ASSERT_EQ(b.columns.size(), a.columns.size());
    for (std::size_t j = 0; j < a.columns.size(); ++j) EXPECT_EQ(b.columns[j].unit, a.columns[j].unit);
  }
  EXPECT_EQ(second.manifest_toml.substr(second.manifest_toml.find('\n', 60)),
            first.manifest_toml.substr(first.manifest_toml.find('\n', 60)));  // same text after the header line
}

TEST(ManifestImport, ManifestErrorsNameTheLine) {
  const std::string m = kManifest;
  {
    const auto bad = replaced(m, "frequency_hz = 1.0", "frequncy_hz = 1.0");
    const auto e = import_error("typo", bad);
    EXPECT_EQ(e.line(), line_containing(bad, "frequncy_hz"));
    EXPECT_CONTAINS(e.what(), "unknown key 'frequncy_hz' (did you mean 'frequency_hz'?)");
  }
  {
    const auto bad = replaced(m, "name = \"sweep25\"", "name = \"sweep25\"\namplitude_deg = 7.5");
    const auto e = import_error("static_amplitude", bad);
    EXPECT_EQ(e.line(), line_containing(bad, "amplitude_deg = 7.5"));
    EXPECT_CONTAINS(e.what(), "key 'amplitude_deg' is only for forced records (this record is static)");
  }
  {
    const auto bad = replaced(m, "frequency_hz = 1.0\n", "");
    const auto e = import_error("no_frequency", bad);
    EXPECT_EQ(e.line(), line_containing(bad, "[[record]]"));  // the first record's table
    EXPECT_CONTAINS(e.what(), "forced record: missing key 'frequency_hz' (number in Hz)");
  }
  {
    const auto bad = replaced(m, "kind = \"rotary\"", "kind = \"spinning\"");
    const auto e = import_error("unknown_kind", bad);
    EXPECT_EQ(e.line(), line_containing(bad, "spinning"));
    EXPECT_CONTAINS(e.what(), "unknown record kind 'spinning' (expected one of: static, forced, rotary, free)");
  }
  {
    const auto bad = replaced(m, "density = 1.225     # kg/m^3\n", "");
    const auto e = import_error("no_density", bad);
    EXPECT_CONTAINS(e.what(), "reference: missing key 'density' (number in kg/m^3)");
  }
  {
    const auto bad = replaced(m, "speed = 25.0", "speed = -25.0");
    const auto e = import_error("negative_speed", bad);
    EXPECT_EQ(e.line(), line_containing(bad, "speed = -25.0"));
    EXPECT_CONTAINS(e.what(), "key 'speed': expected a value > 0, got -25");
  }
  {
    const auto bad = replaced(m, "name = \"sweep25\"", "name = \"forced_a25_f1_A5\"");
    const auto e = import_error("duplicate", bad);
    EXPECT_CONTAINS(e.what(), "record name 'forced_a25_f1_A5' is already used by the record on line " +
                                  std::to_string(line_containing(bad, "[[record]]")));
    EXPECT_EQ(e.line(), line_containing(bad, "[[record]]", 2));
  }
  {
    const auto bad = replaced(m, "inertia = 0.04396848\n", "");
    const auto e = import_error("free_no_inertia", bad);
    EXPECT_CONTAINS(e.what(), "a free record needs the rig inertia");
    EXPECT_EQ(e.line(), line_containing(bad, "file = \"free_a30.csv\"") - 2);
  }
  {
    const auto bad = replaced(m, "alpha_deg = 30.0\nsource", "alpha_deg = \"thirty\"\nsource");
    const auto e = import_error("string_alpha", bad);
    EXPECT_CONTAINS(e.what(), "key 'alpha_deg': expected a number, got a string");
  }
  {
    const auto bad = replaced(m, "span = 0.3875", "span = = 0.3875");
    const auto e = import_error("syntax", bad);
    EXPECT_EQ(e.line(), line_containing(bad, "span = ="));
    EXPECT_CONTAINS(e.what(), "TOML syntax");
  }
  {
    const auto bad = replaced(m, "file = \"rotary_a30.csv\"", "file = \"missing.csv\"");
    const auto e = import_error("missing_file", bad);
    EXPECT_EQ(e.line(), line_containing(bad, "missing.csv"));
    EXPECT_CONTAINS(e.what(), "cannot open the CSV file");
  }
  {
    const auto e = import_error("no_records", "[reference]\nspan = 1\narea = 1\ndensity = 1\nspeed = 1\n");
    EXPECT_CONTAINS(e.what(), "no [[record]] table");
  }
  {
    const auto bad = replaced(m, "units = { Cm_raw = \"N m\" }", "units = { Cq = \"N m\" }");
    const auto e = import_error("unit_of_absent_column", bad);
    EXPECT_CONTAINS(e.what(), "has no column 'Cq'");
  }
}

TEST(ManifestImport, CsvErrorsNameFileAndLine) {
  const std::string m = kManifest;
  const std::string forced = "forced_a25_f1_A5.csv";
  struct Case {
    std::string name, csv, message;
    int line;
  };
  const std::vector<Case> cases = {
      {"missing_column", "# comment\nt,phi\n0,0\n0.1,0\n0.2,0\n",
       "missing column 'Cl' (a forced record needs t, phi, Cl; the header has t, phi)", 2},
      {"non_numeric", "t,phi,Cl\n0,0,0\n0.1,abc,0\n0.2,0,0\n", "column 'phi': non-numeric cell 'abc'", 3},
      {"nan", "t,phi,Cl\n0,0,0\n0.1,0,0\n0.2,0,nan\n", "column 'Cl': cell 'nan' is not finite (NaN or Inf)", 4},
      {"inf", "t,phi,Cl\n0,0,-inf\n0.1,0,0\n0.2,0,0\n", "column 'Cl': cell '-inf' is not finite", 2},
      {"empty_cell", "t,phi,Cl\n0,0,0\n0.1,,0\n0.2,0,0\n", "column 'phi': empty cell", 3},
      {"cell_count", "t,phi,Cl\n0,0,0\n0.1,0,0,7\n0.2,0,0\n", "expected 3 cells (one per header column), got 4", 3},
      {"empty_record", "t,phi,Cl\n# no data\n\n", "empty record: no data rows after the header", 1},
      {"too_short", "t,phi,Cl\n0,0,0\n0.1,0,0\n", "a forced record needs at least 3 data rows, got 2", 3},
      {"non_monotone", "t,phi,Cl\n0,0,0\n0.1,0,0\n# x\n0.1,0,0\n", "column 't' is not strictly increasing (0.1 after 0.1 on line 3)", 5},
      {"duplicate_header", "t,phi,Cl,phi\n0,0,0,0\n", "header: column 'phi' appears twice", 1},
      {"empty_file", "# nothing\n", "no header row", 0},
  };
  for (const auto& c : cases) {
    const auto e = import_error("csv_" + c.name, m, {{forced, c.csv}});
    EXPECT_CONTAINS(e.what(), c.message);
    EXPECT_EQ(e.line(), c.line) << c.name << ": " << e.what();
    EXPECT_EQ(fs::path(e.file()).filename(), forced) << c.name;
  }
  // Static records need phi and Cl; a lone point is a valid static record.
  const auto e = import_error("csv_static", m, {{"static_a25.csv", "phi,Cm_raw\n0,1\n"}});
  EXPECT_CONTAINS(e.what(), "missing column 'Cl' (a static record needs phi, Cl");
}

TEST(ManifestImport, ErrorMessageFormat) {
  EXPECT_STREQ(ImportError("a.csv", 12, "bad").what(), "a.csv:12: bad");
  EXPECT_STREQ(ImportError("m.toml", 0, "bad").what(), "m.toml: bad");
}

TEST(ManifestImport, DocsContainTheGeneratedKeyReference) {
  std::ifstream in(fs::path(WINGROCK_SOURCE_DIR) / "docs" / "campaign-format.md");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string reference = manifest_reference_markdown();
  const bool found = text.str().find(reference) != std::string::npos;
  if (!found) std::ofstream(fs::path(WINGROCK_BINARY_DIR) / "campaign-format-reference.md") << reference;
  EXPECT_TRUE(found) << "docs/campaign-format.md lacks the generated key reference; the current text is in "
                     << WINGROCK_BINARY_DIR << "/campaign-format-reference.md";
  EXPECT_CONTAINS(reference, "`frequency_hz`");
  EXPECT_CONTAINS(reference, "| `inertia` | number | when any record is free");
}

TEST(ManifestImport, ForcedMotionMismatch) {
  // phi = 0.1 + 0.2 sin(2 pi t) sampled at 100 points per period: half-range 0.2 within 0.05 % (cos(pi/100)).
  Record r;
  r.name = "f";
  r.kind = RecordKind::forced;
  r.forced = ForcedMotion{0.1, 0.2, 1.0};
  std::vector<double> t, phi;
  for (int i = 0; i < 200; ++i) {
    t.push_back(0.01 * i);
    phi.push_back(0.1 + 0.2 * std::sin(2 * std::numbers::pi * t.back()));
  }
  r.columns = {{"t", t, "s"}, {"phi", phi, "rad"}, {"Cl", std::vector<double>(t.size(), 0.0), "1"}};
  EXPECT_EQ(forced_motion_mismatch(r), "");
  r.forced->amplitude = 0.2 * 1.06;  // 6 % > 5 %
  EXPECT_CONTAINS(forced_motion_mismatch(r), "the declared amplitude is");
  r.forced->amplitude = 0.2 * 1.04;  // 4 % < 5 %
  EXPECT_EQ(forced_motion_mismatch(r), "");
  r.forced->amplitude = 0.2;
  r.forced->phi0 = 0.0;  // off by 0.1 = 50 % of the amplitude
  EXPECT_CONTAINS(forced_motion_mismatch(r), "centred on 5.7296 deg, the declared phi0 is 0 deg");
  r.kind = RecordKind::free;
  r.forced.reset();
  EXPECT_EQ(forced_motion_mismatch(r), "");
}
