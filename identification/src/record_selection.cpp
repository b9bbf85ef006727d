#include "wingrock/identification/record_selection.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace wingrock::identification {

namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr double kRadPerDeg = std::numbers::pi / 180.0;
constexpr double kRelativeMatch = 1e-9;

const char* kAcceptedForms =
    "NAME (a record name), frequency_hz=F, amplitude_deg=A, alpha_deg=A, every=N or kind=static|forced|rotary|free";

bool same_alpha(double a, double b) { return std::abs(a - b) * kDegPerRad <= kAlphaMatchToleranceDeg; }

bool same_relative(double a, double b) { return std::abs(a - b) <= kRelativeMatch * std::max(std::abs(a), std::abs(b)); }

bool is_dynamic(const datasets::Record& r) {
  return r.kind == datasets::RecordKind::forced || r.kind == datasets::RecordKind::free;
}

std::string g(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

std::string degree_list(const std::vector<double>& radians) {
  std::string s;
  for (double a : radians) s += (s.empty() ? "" : ", ") + g(a * kDegPerRad);
  return s.empty() ? "none" : s;
}

double parse_number(std::string_view text, const std::string& spec) {
  double v = 0.0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size() || !std::isfinite(v))
    throw SelectionError("hold-out '" + spec + "': '" + std::string(text) + "' is not a finite number");
  return v;
}

bool is_record_name(std::string_view s) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

}  // namespace

HoldoutSpec parse_holdout_spec(std::string_view text) {
  HoldoutSpec spec;
  spec.text = std::string(text);
  const auto eq = text.find('=');
  if (eq == std::string_view::npos) {
    if (!is_record_name(text))
      throw SelectionError("unknown hold-out specification '" + spec.text + "' (expected " + kAcceptedForms + ")");
    spec.kind = HoldoutSpec::Kind::record;
    spec.record = spec.text;
    return spec;
  }
  const std::string_view key = text.substr(0, eq), value = text.substr(eq + 1);
  if (key == "frequency_hz") {
    spec.kind = HoldoutSpec::Kind::frequency;
    spec.value = parse_number(value, spec.text);
    if (!(spec.value > 0)) throw SelectionError("hold-out '" + spec.text + "': the frequency must be > 0");
  } else if (key == "amplitude_deg") {
    spec.kind = HoldoutSpec::Kind::amplitude;
    spec.value = parse_number(value, spec.text) * kRadPerDeg;
    if (!(spec.value > 0)) throw SelectionError("hold-out '" + spec.text + "': the amplitude must be > 0");
  } else if (key == "alpha_deg") {
    spec.kind = HoldoutSpec::Kind::alpha;
    spec.value = parse_number(value, spec.text) * kRadPerDeg;
  } else if (key == "every") {
    spec.kind = HoldoutSpec::Kind::every;
    int n = 0;
    const auto r = std::from_chars(value.data(), value.data() + value.size(), n);
    if (r.ec != std::errc() || r.ptr != value.data() + value.size() || n < 2)
      throw SelectionError("hold-out '" + spec.text +
                           "': every=N needs an integer N >= 2 (every N-th dynamic record of each alpha group)");
    spec.every = n;
  } else if (key == "kind") {
    spec.kind = HoldoutSpec::Kind::record_kind;
    const auto k = datasets::parse_record_kind(value);
    if (!k) throw SelectionError("hold-out '" + spec.text + "': expected kind=static, forced, rotary or free");
    spec.record_kind = *k;
  } else {
    throw SelectionError("unknown hold-out specification '" + spec.text + "' (expected " + kAcceptedForms + ")");
  }
  return spec;
}

std::vector<std::size_t> RecordSelection::fit_records() const {
  std::vector<std::size_t> out;
  for (const RecordGroup& g : groups) out.insert(out.end(), g.fit.begin(), g.fit.end());
  return out;
}

std::vector<std::size_t> RecordSelection::holdout_records() const {
  std::vector<std::size_t> out;
  for (const RecordGroup& g : groups) out.insert(out.end(), g.holdout.begin(), g.holdout.end());
  return out;
}

std::vector<double> distinct_alphas(std::span<const datasets::Record> records) {
  std::vector<double> alphas;
  for (const datasets::Record& r : records) {
    const bool known = std::any_of(alphas.begin(), alphas.end(), [&](double a) { return same_alpha(a, r.conditions.alpha); });
    if (!known) alphas.push_back(r.conditions.alpha);
  }
  std::sort(alphas.begin(), alphas.end());
  return alphas;
}

RecordSelection select_records(std::span<const datasets::Record> records, const SelectionOptions& options) {
  std::vector<HoldoutSpec> specs;
  for (const std::string& text : options.holdout) specs.push_back(parse_holdout_spec(text));

  auto wanted_kind = [&](const datasets::Record& r) {
    return std::find(options.kinds.begin(), options.kinds.end(), r.kind) != options.kinds.end();
  };
  std::vector<double> campaign_alphas;
  for (const datasets::Record& r : records)
    if (wanted_kind(r) &&
        !std::any_of(campaign_alphas.begin(), campaign_alphas.end(), [&](double a) { return same_alpha(a, r.conditions.alpha); }))
      campaign_alphas.push_back(r.conditions.alpha);
  std::sort(campaign_alphas.begin(), campaign_alphas.end());
  if (campaign_alphas.empty()) {
    std::string kinds;
    for (auto k : options.kinds) kinds += (kinds.empty() ? "" : ", ") + std::string(datasets::to_string(k));
    throw SelectionError("the campaign has no records of the kinds this fit uses (" + kinds + ")");
  }

  std::vector<double> alphas;
  if (options.alpha_deg.empty()) {
    alphas = campaign_alphas;
  } else {
    for (double deg : options.alpha_deg) {
      const double a = deg * kRadPerDeg;
      const auto it = std::find_if(campaign_alphas.begin(), campaign_alphas.end(), [&](double c) { return same_alpha(c, a); });
      if (it == campaign_alphas.end())
        throw SelectionError("--alpha " + g(deg) + ": no record at this alpha (the campaign has alpha_deg = " +
                             degree_list(campaign_alphas) + ")");
      if (std::none_of(alphas.begin(), alphas.end(), [&](double x) { return x == *it; })) alphas.push_back(*it);
    }
    std::sort(alphas.begin(), alphas.end());
  }

  RecordSelection selection;
  std::vector<std::vector<std::size_t>> members(alphas.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    const datasets::Record& r = records[i];
    const auto it = std::find_if(alphas.begin(), alphas.end(), [&](double a) { return same_alpha(a, r.conditions.alpha); });
    if (!wanted_kind(r) || it == alphas.end()) {
      selection.ignored.push_back(i);
      continue;
    }
    members[static_cast<std::size_t>(it - alphas.begin())].push_back(i);
  }

  std::vector<bool> held(records.size(), false);
  for (const HoldoutSpec& spec : specs) {
    std::size_t matched = 0;
    auto hold = [&](std::size_t i) {
      held[i] = true;
      ++matched;
    };
    for (std::size_t gi = 0; gi < alphas.size(); ++gi) {
      std::size_t dynamic_rank = 0;
      for (std::size_t i : members[gi]) {
        const datasets::Record& r = records[i];
        switch (spec.kind) {
          case HoldoutSpec::Kind::record:
            if (r.name == spec.record) hold(i);
            break;
          case HoldoutSpec::Kind::frequency:
            if (r.forced && same_relative(r.forced->frequency, spec.value)) hold(i);
            break;
          case HoldoutSpec::Kind::amplitude:
            if (r.forced && std::abs(r.forced->amplitude - spec.value) * kDegPerRad <= kAlphaMatchToleranceDeg) hold(i);
            break;
          case HoldoutSpec::Kind::alpha:
            if (same_alpha(alphas[gi], spec.value)) hold(i);
            break;
          case HoldoutSpec::Kind::every:
            if (is_dynamic(r) && ++dynamic_rank % static_cast<std::size_t>(spec.every) == 0) hold(i);
            break;
          case HoldoutSpec::Kind::record_kind:
            if (r.kind == spec.record_kind) hold(i);
            break;
        }
      }
    }
    if (matched > 0) continue;
    switch (spec.kind) {
      case HoldoutSpec::Kind::record: {
        const bool exists = std::any_of(records.begin(), records.end(), [&](const auto& r) { return r.name == spec.record; });
        throw SelectionError("hold-out '" + spec.text + "': " +
                             (exists ? std::string("that record is not used by this fit (another kind or alpha)")
                                     : std::string("no record of that name in the campaign (a NAME spec, or one of "
                                                   "frequency_hz=F, amplitude_deg=A, alpha_deg=A, every=N, kind=K)")));
      }
      case HoldoutSpec::Kind::frequency:
      case HoldoutSpec::Kind::amplitude: {
        std::vector<double> available;
        for (const auto& group : members)
          for (std::size_t i : group)
            if (records[i].forced) {
              const double v = spec.kind == HoldoutSpec::Kind::frequency ? records[i].forced->frequency
                                                                          : records[i].forced->amplitude * kDegPerRad;
              if (std::none_of(available.begin(), available.end(), [&](double x) { return same_relative(x, v); }))
                available.push_back(v);
            }
        std::sort(available.begin(), available.end());
        std::string list;
        for (double v : available) list += (list.empty() ? "" : ", ") + g(v);
        throw SelectionError("hold-out '" + spec.text + "': no forced record matches (the selection has " +
                             (spec.kind == HoldoutSpec::Kind::frequency ? "frequency_hz = " : "amplitude_deg = ") +
                             (list.empty() ? "none" : list) + ")");
      }
      case HoldoutSpec::Kind::alpha:
        throw SelectionError("hold-out '" + spec.text + "': no selected record at this alpha (alpha_deg = " +
                             degree_list(alphas) + ")");
      case HoldoutSpec::Kind::every:
        throw SelectionError("hold-out '" + spec.text + "': no alpha group has " + std::to_string(spec.every) +
                             " or more dynamic records");
      case HoldoutSpec::Kind::record_kind:
        throw SelectionError("hold-out '" + spec.text + "': the selection has no " +
                             std::string(datasets::to_string(spec.record_kind)) + " records");
    }
  }

  for (std::size_t gi = 0; gi < alphas.size(); ++gi) {
    RecordGroup group;
    group.alpha = records[members[gi].front()].conditions.alpha;
    for (std::size_t i : members[gi]) (held[i] ? group.holdout : group.fit).push_back(i);
    selection.groups.push_back(std::move(group));
  }
  if (std::all_of(selection.groups.begin(), selection.groups.end(), [](const RecordGroup& g) { return g.fit.empty(); }))
    throw SelectionError("the hold-out specifications leave no record to fit");
  return selection;
}

rom::RigParameters common_rig(std::span<const datasets::Record> records, std::span<const std::size_t> indices,
                              std::span<const std::size_t> fallback) {
  struct Field {
    const char* name;
    double datasets::RecordConditions::*member;
    double rom::RigParameters::*target;
  };
  const Field fields[] = {{"inertia", &datasets::RecordConditions::inertia, &rom::RigParameters::inertia},
                          {"span", &datasets::RecordConditions::span, &rom::RigParameters::span},
                          {"area", &datasets::RecordConditions::area, &rom::RigParameters::area},
                          {"density", &datasets::RecordConditions::density, &rom::RigParameters::density},
                          {"speed", &datasets::RecordConditions::speed, &rom::RigParameters::speed}};
  rom::RigParameters rig;
  for (const Field& f : fields) {
    const datasets::Record* first = nullptr;
    auto scan = [&](std::span<const std::size_t> which) {
      for (std::size_t i : which) {
        const datasets::Record& r = records[i];
        const double v = r.conditions.*f.member;
        if (std::isnan(v)) continue;
        if (!first) {
          first = &r;
          rig.*f.target = v;
        } else if (!same_relative(v, first->conditions.*f.member)) {
          throw SelectionError(std::string("the records describe different rigs: ") + f.name + " = " + g(v) +
                               " in record '" + r.name + "' but " + g(first->conditions.*f.member) + " in record '" +
                               first->name + "' (fit records of one rig only)");
        }
      }
    };
    scan(indices);
    if (!first) scan(fallback);
    if (!first)
      throw SelectionError(std::string("no selected record gives the rig's ") + f.name +
                           (fallback.empty() ? std::string() : std::string(", nor any other record of the store")) +
                           " (the model file needs it; set it in the campaign's conditions)");
  }
  return rig;
}

}  // namespace wingrock::identification
