// Campaign store: a written campaign reads back bit for bit (values, units, column and record order,
// unknown conditions), long histories are compressed, the schema name and version are checked, a failed
// write leaves the target untouched with no temporary file, and Record::validate names each violated
// constraint.

#include "wingrock/datasets/campaign.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "wingrock/datasets/h5_file.hpp"

namespace fs = std::filesystem;
using namespace wingrock::datasets;

namespace {

fs::path fresh_directory(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("wingrock_campaign_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::size_t file_count(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++n;
  return n;
}

std::string file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

RecordConditions tunnel_conditions(double alpha) {
  RecordConditions c;
  c.alpha = alpha;
  c.speed = 25.0;
  c.density = 1.225;
  c.span = 0.3875;
  c.area = 0.211;
  c.chord = 1.090;
  return c;
}

Record forced_record(const std::string& name, std::size_t n) {
  Record r;
  r.name = name;
  r.kind = RecordKind::forced;
  r.conditions = tunnel_conditions(25.0 * M_PI / 180.0);
  r.conditions.reynolds = 1.8e6;
  r.forced = ForcedMotion{0.01, 5.0 * M_PI / 180.0, 1.0};
  std::vector<double> t(n), phi(n), cl(n), cm(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = 0.002 * static_cast<double>(i);
    phi[i] = r.forced->phi0 + r.forced->amplitude * std::sin(2 * M_PI * t[i]);
    cl[i] = -0.05 * phi[i] + 1e-3 * std::cos(17.0 * t[i]);
    cm[i] = std::nextafter(-0.0, 1.0) * static_cast<double>(i);  // denormals survive too
  }
  // Non-alphabetical order: the store keeps the order given.
  r.columns = {{"t", t, "s"}, {"phi", phi, "rad"}, {"Cl", cl, "1"}, {"Cm", cm, "1"}};
  r.provenance.source = "synthetic";
  r.provenance.original_file = "forced_a25_f1_A5.csv";
  return r;
}

Record static_record(const std::string& name) {
  Record r;
  r.name = name;
  r.kind = RecordKind::static_points;
  r.conditions = tunnel_conditions(0.349);
  r.columns = {{"phi", {-0.5, 0.0, 0.5}, "rad"}, {"Cl", {0.02, -0.0, -0.02}, "1"}};
  r.provenance.source = "experiment";
  r.provenance.citation = "Arena & Nelson, J. Aircraft 31(5), 1994";
  return r;
}

Record free_record(const std::string& name) {
  Record r;
  r.name = name;
  r.kind = RecordKind::free;
  r.conditions = tunnel_conditions(0.5);
  r.conditions.inertia = 0.04396848;
  r.conditions.inertia_nondim = 0.4;
  r.conditions.mach = 0.07;
  r.columns = {{"t", {0.0, 0.1, 0.2, 0.3}, "s"},
               {"phi", {0.1, 0.12, 0.11, 0.05}, "rad"},
               {"p", {0.3, 0.1, -0.4, -0.7}, "rad/s"},
               {"Cl", {0.0, 0.001, 0.002, 0.003}, "1"}};
  r.provenance.source = "fullorder";
  r.provenance.solver_version = "wingrock 0.1.0";
  r.provenance.case_toml = "[case]\nmesh = \"delta80\"\n";
  r.provenance.compute_seconds = 1234.5678;
  return r;
}

Record rotary_record(const std::string& name) {
  Record r;
  r.name = name;
  r.kind = RecordKind::rotary;
  r.conditions = tunnel_conditions(0.4);
  r.columns = {{"omega", {-2.0, 0.0, 2.0}, "rad/s"}, {"Cl", {0.01, 0.0, -0.01}, "1"}};
  return r;
}

Campaign sample_campaign() {
  Campaign c;
  c.description = "delta 80 deg, free-to-roll rig";
  c.created_by = "wingrock test";
  c.source = "synthetic";
  c.citation = "none";
  c.manifest_toml = "[reference]\nspan = 0.3875\n";
  // Long enough (> 4096 samples) to be chunked and compressed.
  c.records = {forced_record("zeta_forced", 6000), static_record("alpha_static"), free_record("free-1"),
               rotary_record("rot.1")};
  return c;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same_bits(double a, double b, const std::string& what) {
  EXPECT_TRUE(same_bits(a, b)) << what << ": " << a << " vs " << b;
}

void expect_same_conditions(const RecordConditions& a, const RecordConditions& b, const std::string& what) {
  expect_same_bits(a.alpha, b.alpha, what + " alpha");
  expect_same_bits(a.speed, b.speed, what + " speed");
  expect_same_bits(a.density, b.density, what + " density");
  expect_same_bits(a.mach, b.mach, what + " mach");
  expect_same_bits(a.reynolds, b.reynolds, what + " reynolds");
  expect_same_bits(a.span, b.span, what + " span");
  expect_same_bits(a.area, b.area, what + " area");
  expect_same_bits(a.chord, b.chord, what + " chord");
  expect_same_bits(a.inertia, b.inertia, what + " inertia");
  expect_same_bits(a.inertia_nondim, b.inertia_nondim, what + " inertia_nondim");
}

}  // namespace

TEST(Campaign, KindNamesRoundTrip) {
  for (auto kind : {RecordKind::static_points, RecordKind::forced, RecordKind::rotary, RecordKind::free})
    EXPECT_EQ(parse_record_kind(to_string(kind)), kind);
  EXPECT_EQ(to_string(RecordKind::static_points), "static");
  EXPECT_FALSE(parse_record_kind("oscillating").has_value());
}

TEST(Campaign, RoundTripIsBitExact) {
  const fs::path dir = fresh_directory("roundtrip");
  const fs::path path = dir / "campaign.h5";
  const Campaign written = sample_campaign();
  write_campaign(path, written);
  const Campaign read = read_campaign(path);

  EXPECT_EQ(read.description, written.description);
  EXPECT_EQ(read.created_by, written.created_by);
  EXPECT_EQ(read.source, written.source);
  EXPECT_EQ(read.citation, written.citation);
  EXPECT_EQ(read.manifest_toml, written.manifest_toml);
  ASSERT_EQ(read.records.size(), written.records.size());
  for (std::size_t i = 0; i < written.records.size(); ++i) {
    const Record& a = written.records[i];
    const Record& b = read.records[i];
    EXPECT_EQ(b.name, a.name);  // order of records preserved (not alphabetical)
    EXPECT_EQ(b.kind, a.kind);
    expect_same_conditions(a.conditions, b.conditions, a.name);
    ASSERT_EQ(b.forced.has_value(), a.forced.has_value()) << a.name;
    if (a.forced) {
      expect_same_bits(a.forced->phi0, b.forced->phi0, a.name + " phi0");
      expect_same_bits(a.forced->amplitude, b.forced->amplitude, a.name + " amplitude");
      expect_same_bits(a.forced->frequency, b.forced->frequency, a.name + " frequency");
    }
    EXPECT_EQ(b.provenance.source, a.provenance.source);
    EXPECT_EQ(b.provenance.citation, a.provenance.citation);
    EXPECT_EQ(b.provenance.solver_version, a.provenance.solver_version);
    EXPECT_EQ(b.provenance.case_toml, a.provenance.case_toml);
    EXPECT_EQ(b.provenance.original_file, a.provenance.original_file);
    // compute_seconds: absent stays unknown (NaN), present round-trips bit for bit
    if (std::isnan(a.provenance.compute_seconds)) EXPECT_TRUE(std::isnan(b.provenance.compute_seconds)) << a.name;
    else expect_same_bits(a.provenance.compute_seconds, b.provenance.compute_seconds, a.name + " compute_seconds");
    ASSERT_EQ(b.columns.size(), a.columns.size()) << a.name;
    for (std::size_t c = 0; c < a.columns.size(); ++c) {
      EXPECT_EQ(b.columns[c].name, a.columns[c].name);  // column order preserved
      EXPECT_EQ(b.columns[c].unit, a.columns[c].unit);
      ASSERT_EQ(b.columns[c].values.size(), a.columns[c].values.size());
      EXPECT_EQ(std::memcmp(b.columns[c].values.data(), a.columns[c].values.data(),
                            a.columns[c].values.size() * sizeof(double)),
                0)
          << a.name << "/" << a.columns[c].name;
    }
  }
  EXPECT_TRUE(std::isnan(read.find("alpha_static")->conditions.inertia));  // unknown stays unknown
  EXPECT_EQ(read.find("nope"), nullptr);

  H5File file(path, H5File::Mode::read_only);
  EXPECT_TRUE(file.is_compressed("/records/zeta_forced/columns/t"));
  EXPECT_EQ(file.read_string_attribute("/", "schema"), "wingrock-campaign");
  EXPECT_EQ(file.read_int64_attribute("/", "schema_version"), 1);
}

TEST(Campaign, ListRecordsWithoutHistories) {
  const fs::path dir = fresh_directory("list");
  const fs::path path = dir / "campaign.h5";
  write_campaign(path, sample_campaign());
  const auto summaries = list_records(path);
  ASSERT_EQ(summaries.size(), 4u);
  EXPECT_EQ(summaries[0].name, "zeta_forced");
  EXPECT_EQ(summaries[0].kind, RecordKind::forced);
  EXPECT_EQ(summaries[0].samples, 6000u);
  EXPECT_EQ(summaries[0].column_names, (std::vector<std::string>{"t", "phi", "Cl", "Cm"}));
  ASSERT_TRUE(summaries[0].forced.has_value());
  EXPECT_EQ(summaries[0].forced->frequency, 1.0);
  EXPECT_EQ(summaries[2].kind, RecordKind::free);
  EXPECT_EQ(summaries[2].conditions.inertia, 0.04396848);
  EXPECT_EQ(summaries[3].samples, 3u);
}

TEST(Campaign, RecordAccessors) {
  const Record r = static_record("s");
  EXPECT_TRUE(r.has_column("Cl"));
  EXPECT_FALSE(r.has_column("t"));
  EXPECT_EQ(r.column("phi")[2], 0.5);
  EXPECT_EQ(r.size(), 3u);
  try {
    (void)r.column("Cn");
    FAIL() << "no exception";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("'s'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'Cn'"), std::string::npos) << e.what();
  }
}

TEST(Campaign, FailedWriteLeavesTargetUntouched) {
  const fs::path dir = fresh_directory("failed");
  const fs::path path = dir / "campaign.h5";
  write_campaign(path, sample_campaign());
  const std::string before = file_bytes(path);

  Campaign bad = sample_campaign();
  bad.records[1].columns[1].values[1] = std::nan("");
  try {
    write_campaign(path, bad);
    FAIL() << "no exception";
  } catch (const CampaignError& e) {
    EXPECT_NE(std::string(e.what()).find("alpha_static"), std::string::npos) << e.what();
  }
  Campaign duplicate = sample_campaign();
  duplicate.records.push_back(static_record("alpha_static"));
  EXPECT_THROW(write_campaign(path, duplicate), CampaignError);

  EXPECT_EQ(file_bytes(path), before);
  EXPECT_EQ(file_count(dir), 1u);  // no temporary file left behind
  EXPECT_EQ(read_campaign(path).records.size(), 4u);
}

TEST(Campaign, ReaderChecksSchemaNameAndVersion) {
  const fs::path dir = fresh_directory("schema");
  {
    H5File file(dir / "newer.h5", H5File::Mode::create_truncate);
    file.write_attribute("/", "schema", std::string("wingrock-campaign"));
    file.write_attribute("/", "schema_version", std::int64_t{2});
    file.create_group("/records");
  }
  try {
    (void)read_campaign(dir / "newer.h5");
    FAIL() << "no exception";
  } catch (const CampaignError& e) {
    EXPECT_NE(std::string(e.what()).find("schema version 2 is newer than this wingrock supports (1)"), std::string::npos)
        << e.what();
  }
  {
    H5File file(dir / "results.h5", H5File::Mode::create_truncate);
    file.write_attribute("/", "command", std::string("simulate"));
  }
  try {
    (void)read_campaign(dir / "results.h5");
    FAIL() << "no exception";
  } catch (const CampaignError& e) {
    EXPECT_NE(std::string(e.what()).find("not a wingrock campaign"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)read_campaign(dir / "missing.h5"), CampaignError);
  EXPECT_THROW((void)list_records(dir / "newer.h5"), CampaignError);
}

namespace {

// The first violated constraint, or "" when valid.
std::string problem_after(Record r, const std::function<void(Record&)>& change) {
  change(r);
  return r.validate();
}

void expect_problem(const Record& r, const std::function<void(Record&)>& change, const std::string& fragment) {
  const std::string problem = problem_after(r, change);
  EXPECT_NE(problem.find(fragment), std::string::npos) << "got: '" << problem << "' expected: " << fragment;
}

}  // namespace

TEST(Campaign, ValidateNamesEachConstraint) {
  const Record forced = forced_record("f", 10);
  EXPECT_EQ(forced.validate(), "");
  EXPECT_EQ(static_record("s").validate(), "");
  EXPECT_EQ(free_record("fr").validate(), "");
  EXPECT_EQ(rotary_record("r").validate(), "");

  expect_problem(forced, [](Record& r) { r.name = "a/b"; }, "name");
  expect_problem(forced, [](Record& r) { r.columns.erase(r.columns.begin()); }, "needs column 't'");
  expect_problem(forced, [](Record& r) { r.columns[3].values.pop_back(); }, "column 'Cm' has 9 rows");
  expect_problem(forced, [](Record& r) { r.columns[3].name = "Cl"; }, "column 'Cl' appears twice");
  expect_problem(forced, [](Record& r) { r.columns[2].values[4] = INFINITY; }, "column 'Cl' is not finite at row 4");
  expect_problem(forced, [](Record& r) { r.columns[0].values[7] = r.columns[0].values[6]; },
                 "column 't' is not strictly increasing at row 7");
  expect_problem(forced, [](Record& r) { for (auto& c : r.columns) c.values.resize(2); }, "at least 3 rows");
  expect_problem(forced, [](Record& r) { r.conditions.alpha = kUnknown; }, "'alpha'");
  expect_problem(forced, [](Record& r) { r.conditions.speed = 0.0; }, "'speed' must be given and > 0");
  expect_problem(forced, [](Record& r) { r.conditions.density = kUnknown; }, "'density'");
  expect_problem(forced, [](Record& r) { r.conditions.span = -1.0; }, "'span'");
  expect_problem(forced, [](Record& r) { r.conditions.area = kUnknown; }, "'area'");
  expect_problem(forced, [](Record& r) { r.conditions.chord = -0.1; }, "'chord' must be > 0 when given");
  expect_problem(forced, [](Record& r) { r.forced.reset(); }, "needs its forced motion");
  expect_problem(forced, [](Record& r) { r.forced->amplitude = 0.0; }, "'amplitude' must be > 0");
  expect_problem(forced, [](Record& r) { r.forced->frequency = -1.0; }, "'frequency' must be > 0");
  expect_problem(static_record("s"), [](Record& r) { r.forced = ForcedMotion{0, 0.1, 1}; },
                 "only forced records have a forced motion");
  expect_problem(static_record("s"), [](Record& r) { for (auto& c : r.columns) c.values.clear(); },
                 "at least 1 rows");
  expect_problem(free_record("fr"), [](Record& r) { r.conditions.inertia = kUnknown; }, "needs condition 'inertia'");
  expect_problem(rotary_record("r"), [](Record& r) { r.columns[0].name = "Omega"; }, "needs column 'omega'");
}
