// Record selection: alpha groups (match within 1e-6 deg), the --alpha filter, every hold-out form and
// its errors, and the rig shared by the records.

#include "wingrock/identification/record_selection.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace wingrock::identification {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

datasets::Record record(const std::string& name, datasets::RecordKind kind, double alpha_deg, double f = 1.0,
                        double amplitude_deg = 5.0) {
  datasets::Record r;
  r.name = name;
  r.kind = kind;
  r.conditions.alpha = alpha_deg * kDeg;
  r.conditions.speed = 20.0;
  r.conditions.density = 1.2;
  r.conditions.span = 0.4;
  r.conditions.area = 0.2;
  r.conditions.inertia = 0.04;
  if (kind == datasets::RecordKind::forced) r.forced = datasets::ForcedMotion{0.0, amplitude_deg * kDeg, f};
  return r;
}

using K = datasets::RecordKind;

// 0..9: two alphas (20 deg given twice within 1e-7 deg), forced at 1 and 2 Hz, free, static, rotary.
std::vector<datasets::Record> campaign() {
  return {record("s20", K::static_points, 20.0),  record("f20_1", K::forced, 20.0, 1.0, 5.0),
          record("f20_2", K::forced, 20.0 + 1e-7, 2.0, 10.0), record("free20", K::free, 20.0),
          record("f20_3", K::forced, 20.0, 3.0, 5.0),  record("rot20", K::rotary, 20.0),
          record("s25", K::static_points, 25.0),  record("f25_1", K::forced, 25.0, 1.0, 5.0),
          record("f25_2", K::forced, 25.0, 2.0, 10.0), record("rot30", K::rotary, 30.0)};
}

std::string error_of(const std::vector<datasets::Record>& records, const SelectionOptions& o) {
  try {
    select_records(records, o);
  } catch (const SelectionError& e) {
    return e.what();
  }
  return "";
}

TEST(RecordSelection, GroupsByAlphaAndIgnoresOtherKinds) {
  const auto records = campaign();
  const RecordSelection s = select_records(records, {});
  ASSERT_EQ(s.groups.size(), 2u);  // 20 deg (one group despite the 1e-7 deg offset) and 25 deg
  EXPECT_EQ(s.groups[0].alpha, 20.0 * kDeg);
  EXPECT_EQ(s.groups[0].fit, (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(s.groups[1].fit, (std::vector<std::size_t>{6, 7, 8}));
  EXPECT_EQ(s.ignored, (std::vector<std::size_t>{5, 9}));  // rotary records
  EXPECT_TRUE(s.holdout_records().empty());
  EXPECT_EQ(distinct_alphas(records).size(), 3u);
}

TEST(RecordSelection, AlphaFilter) {
  const auto records = campaign();
  SelectionOptions o;
  o.alpha_deg = {25.0 + 5e-7};  // within 1e-6 deg
  const RecordSelection s = select_records(records, o);
  ASSERT_EQ(s.groups.size(), 1u);
  EXPECT_EQ(s.groups[0].fit, (std::vector<std::size_t>{6, 7, 8}));
  o.alpha_deg = {22.0};
  const std::string e = error_of(records, o);
  EXPECT_NE(e.find("--alpha 22"), std::string::npos) << e;
  EXPECT_NE(e.find("alpha_deg = 20, 25"), std::string::npos) << e;  // the available ones (of the kinds used)
}

TEST(RecordSelection, HoldOutForms) {
  const auto records = campaign();
  auto held = [&](std::vector<std::string> specs) {
    SelectionOptions o;
    o.holdout = std::move(specs);
    return select_records(records, o).holdout_records();
  };
  EXPECT_EQ(held({"f25_2"}), (std::vector<std::size_t>{8}));
  EXPECT_EQ(held({"frequency_hz=2"}), (std::vector<std::size_t>{2, 8}));
  EXPECT_EQ(held({"amplitude_deg=10"}), (std::vector<std::size_t>{2, 8}));
  EXPECT_EQ(held({"alpha_deg=25"}), (std::vector<std::size_t>{6, 7, 8}));
  // every=2: the 2nd, 4th ... dynamic record of each group (20 deg: f20_1, f20_2, free20, f20_3).
  EXPECT_EQ(held({"every=2"}), (std::vector<std::size_t>{2, 4, 8}));
  EXPECT_EQ(held({"every=3", "s20"}), (std::vector<std::size_t>{0, 3}));
  // kind=K: every record of that kind (the one free release; the static points of both groups).
  EXPECT_EQ(held({"kind=free"}), (std::vector<std::size_t>{3}));
  EXPECT_EQ(held({"kind=static"}), (std::vector<std::size_t>{0, 6}));
  const RecordSelection s = [&] {
    SelectionOptions o;
    o.holdout = {"alpha_deg=25"};
    return select_records(records, o);
  }();
  EXPECT_TRUE(s.groups[1].fit.empty());  // the whole group is held out, still listed
}

TEST(RecordSelection, HoldOutErrors) {
  const auto records = campaign();
  auto error = [&](const std::string& spec) {
    SelectionOptions o;
    o.holdout = {spec};
    return error_of(records, o);
  };
  std::string e = error("speed=3");
  EXPECT_NE(e.find("unknown hold-out specification 'speed=3'"), std::string::npos) << e;
  EXPECT_NE(e.find("frequency_hz=F, amplitude_deg=A, alpha_deg=A, every=N or kind=static|forced|rotary|free"),
            std::string::npos) << e;
  EXPECT_NE(error("no such record!").find("unknown hold-out specification"), std::string::npos);
  e = error("nosuch");
  EXPECT_NE(e.find("no record of that name"), std::string::npos) << e;
  e = error("rot20");
  EXPECT_NE(e.find("not used by this fit"), std::string::npos) << e;
  e = error("frequency_hz=5");
  EXPECT_NE(e.find("frequency_hz = 1, 2, 3"), std::string::npos) << e;
  e = error("amplitude_deg=7");
  EXPECT_NE(e.find("amplitude_deg = 5, 10"), std::string::npos) << e;
  EXPECT_NE(error("alpha_deg=30").find("no selected record at this alpha"), std::string::npos);
  EXPECT_NE(error("every=1").find("N >= 2"), std::string::npos);
  EXPECT_NE(error("every=x").find("N >= 2"), std::string::npos);
  EXPECT_NE(error("frequency_hz=abc").find("not a finite number"), std::string::npos);
  EXPECT_NE(error("every=9").find("no alpha group has 9"), std::string::npos);
  EXPECT_NE(error("kind=steady").find("expected kind=static, forced, rotary or free"), std::string::npos);
  EXPECT_NE(error("kind=rotary").find("the selection has no rotary records"), std::string::npos);  // rotary: not fitted
  // Holding out everything leaves nothing to fit.
  SelectionOptions all;
  all.holdout = {"alpha_deg=20", "alpha_deg=25"};
  EXPECT_NE(error_of(records, all).find("no record to fit"), std::string::npos);
  // No records of the wanted kinds at all.
  SelectionOptions rotary_only;
  rotary_only.kinds = {K::free};
  EXPECT_NO_THROW(select_records(records, rotary_only));
  const std::vector<datasets::Record> only_rotary = {records[5]};
  EXPECT_NE(error_of(only_rotary, {}).find("no records of the kinds"), std::string::npos);
}

TEST(RecordSelection, CommonRigAndConflicts) {
  auto records = campaign();
  records[0].conditions.inertia = datasets::kUnknown;  // skipped
  const std::vector<std::size_t> all = {0, 1, 2, 3};
  const rom::RigParameters rig = common_rig(records, all);
  EXPECT_EQ(rig.inertia, 0.04);
  EXPECT_EQ(rig.span, 0.4);
  EXPECT_EQ(rig.area, 0.2);
  EXPECT_EQ(rig.density, 1.2);
  EXPECT_EQ(rig.speed, 20.0);
  EXPECT_TRUE(rig.validate().empty());
  records[2].conditions.speed = 25.0;
  try {
    common_rig(records, all);
    ADD_FAILURE() << "conflicting speeds accepted";
  } catch (const SelectionError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("speed = 25 in record 'f20_2' but 20 in record 's20'"), std::string::npos) << what;
  }
  records[2].conditions.speed = 20.0;
  // A value the fitted records lack comes from the other records of the store (their own conflicts
  // checked too); the fitted records' own value wins over the others'.
  for (std::size_t i : {0, 1}) records[i].conditions.inertia = datasets::kUnknown;
  records[3].conditions.inertia = 0.05;
  EXPECT_EQ(common_rig(records, std::vector<std::size_t>{0, 1}, std::vector<std::size_t>{3}).inertia, 0.05);
  EXPECT_EQ(common_rig(records, std::vector<std::size_t>{0, 2}, std::vector<std::size_t>{3}).inertia, 0.04);
  records[1].conditions.inertia = 0.06;
  EXPECT_THROW(common_rig(records, std::vector<std::size_t>{0}, std::vector<std::size_t>{1, 3}), SelectionError);
  for (auto& r : records) r.conditions.inertia = datasets::kUnknown;
  try {
    common_rig(records, std::vector<std::size_t>{0, 1});
    ADD_FAILURE() << "missing inertia accepted";
  } catch (const SelectionError& e) {
    EXPECT_NE(std::string(e.what()).find("inertia"), std::string::npos);
  }
}

}  // namespace
}  // namespace wingrock::identification
