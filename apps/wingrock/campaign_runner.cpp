#include "wingrock/campaign_runner.hpp"

#include <algorithm>
#include <chrono>
#include <string_view>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <numeric>
#include <sstream>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <nlohmann/json.hpp>

#include "wingrock/interrupt_guard.hpp"
#include "wingrock/output_files.hpp"
#include "wingrock/progress.hpp"
#include "wingrock/solve_case.hpp"
#include "wingrock/solve_command.hpp"

namespace wingrock::cli {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

class CampaignInterrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

datasets::Column column(std::string name, std::vector<double> values, std::string unit) {
  return datasets::Column{std::move(name), std::move(values), std::move(unit)};
}

// A stream that discards what the solver would print in a campaign.
class NullBuffer : public std::streambuf {
 protected:
  int overflow(int c) override { return c; }
};

// The solver's output silenced (a campaign prints its own progress).
CommandContext quiet_context(const CommandContext& context) {
  static NullBuffer null_buffer;
  static std::ostream null_stream(&null_buffer);
  return CommandContext{null_stream, null_stream, true, context.command_line};
}

// Forwards the solver's per-step progress lines ("solve: step ...", which carry the time left) of a
// running case to the campaign's stderr, prefixed with the case name, at most one per `interval`
// (and the first); everything else the solver prints is dropped.
class StepProgressBuffer : public std::streambuf {
 public:
  StepProgressBuffer(std::ostream& to, std::string prefix, std::chrono::seconds interval)
      : to_(to), prefix_(std::move(prefix)), interval_(interval) {}

 protected:
  int overflow(int c) override {
    if (c == traits_type::eof()) return c;
    if (c != '\n') {
      line_.push_back(static_cast<char>(c));
      return c;
    }
    constexpr std::string_view kStep = "solve: step ";
    const auto now = std::chrono::steady_clock::now();
    if (line_.rfind(kStep, 0) == 0 && (!shown_ || now - last_ >= interval_)) {
      to_ << (prefix_ + line_.substr(kStep.size() - 5) + "\n") << std::flush;  // one write: ranks share stderr
      last_ = now;
      shown_ = true;
    }
    line_.clear();
    return c;
  }

 private:
  std::ostream& to_;
  std::string prefix_, line_;
  std::chrono::seconds interval_;
  std::chrono::steady_clock::time_point last_{};
  bool shown_ = false;
};

// The precursor of a settled case (CampaignCase::settle_toml, written by prepare_case as settle.toml):
// run into case_dir/settle/ unless its summary says completed; resumed from its checkpoint when there is
// one. Throws CampaignInterrupted / std::runtime_error as the case itself would.
void run_settle(const CampaignCase& c, const fs::path& case_dir, const CommandContext& quiet) {
  const fs::path dir = case_dir / "settle";
  const fs::path summary_path = dir / "summary.json";
  auto summary = [&] {
    json j;
    if (fs::exists(summary_path)) j = json::parse(read_text(summary_path), nullptr, false);
    return j.is_object() ? j : json::object();
  };
  if (summary().value("stop_reason", "") == "completed") return;
  SolveSettings s;
  s.case_file = (case_dir / "settle.toml").string();
  s.out = dir.string();
  s.resume = fs::exists(dir / "checkpoint.h5");
  const int code = run_solve(s, quiet);
  const json j = summary();
  if (j.value("stop_reason", "") == "interrupted")
    throw CampaignInterrupted("case " + c.name + " interrupted in its precursor (settle/; rerun to resume)");
  if (code != 0 || j.value("stop_reason", "") != "completed")
    throw std::runtime_error("the precursor run (settle.toml) exited with code " + std::to_string(code) + " (" +
                             j.value("stop_reason", std::string("?")) + ")");
}

}  // namespace

CaseRunner solve_case_runner(const CommandContext& context) {
  return [&context](const CampaignCase& c, const fs::path& case_dir, bool resume) {
    const CommandContext quiet = quiet_context(context);
    if (!c.settle_toml.empty()) run_settle(c, case_dir, quiet);
    SolveSettings s;
    s.case_file = (case_dir / "case.toml").string();
    s.out = (case_dir / "solve").string();
    s.resume = resume;
    // Unsteady cases run for hours: their step lines (step n/N, time left) every minute.
    StepProgressBuffer progress(context.err, "campaign: " + c.name + ": ", std::chrono::seconds(60));
    std::ostream progress_stream(&progress);
    const CommandContext forwarding{quiet.out, progress_stream, false, context.command_line};
    const int code = run_solve(s, context.quiet || c.kind == "static" ? quiet : forwarding);
    const fs::path summary_path = case_dir / "solve" / "summary.json";
    json summary;
    if (fs::exists(summary_path)) summary = json::parse(read_text(summary_path), nullptr, false);
    if (summary.is_object() && summary.value("stop_reason", "") == "interrupted")
      throw CampaignInterrupted("case " + c.name + " interrupted (its checkpoint is kept; rerun to resume)");
    if (code != 0 || !summary.is_object())
      throw std::runtime_error("the solve exited with code " + std::to_string(code) +
                               (summary.is_object() ? " (" + summary.value("stop_reason", std::string("?")) + ")" : ""));
    if (c.kind != "static") {
      // The unsteady solve wrote its record (named after the case) into its campaign file.
      const fs::path store = case_dir / "solve" / "campaign.h5";
      const datasets::Campaign written = datasets::read_campaign(store);
      const datasets::Record* record = written.find(c.name);
      if (!record) throw std::runtime_error(store.string() + " holds no record '" + c.name + "'");
      return std::vector<datasets::Record>{*record};
    }
    const SolveCase sc = load_solve_case(s.case_file);
    datasets::Record r;
    r.name = c.name;
    r.kind = datasets::RecordKind::static_points;
    r.conditions.alpha = c.theta;
    r.conditions.speed = sc.free_stream.speed;
    r.conditions.density = sc.free_stream.density;
    r.conditions.mach = sc.free_stream.mach;
    if (sc.free_stream.reynolds > 0.0) r.conditions.reynolds = sc.free_stream.reynolds;
    r.conditions.span = sc.reference.span;
    r.conditions.area = sc.reference.area;
    r.conditions.chord = sc.reference.chord;
    const json& k = summary["coefficients"];
    r.columns = {column("phi", {c.phi}, "rad"),
                 column("Cl", {k.at("Cl").get<double>()}, "1"),
                 column("CL", {k.at("CL").get<double>()}, "1"),
                 column("CD", {k.at("CD").get<double>()}, "1"),
                 column("CY", {k.at("CY").get<double>()}, "1"),
                 column("Cm", {k.at("Cm").get<double>()}, "1"),
                 column("Cn", {k.at("Cn").get<double>()}, "1"),
                 column("alpha_flow", {sc.free_stream.alpha}, "rad"),
                 column("beta_flow", {sc.free_stream.beta}, "rad"),
                 column("residual_drop_orders", {summary.value("residual_drop_orders", 0.0)}, "1"),
                 column("converged", {summary.value("converged", false) ? 1.0 : 0.0}, "1")};
    r.provenance.source = "fullorder";
    r.provenance.solver_version = std::string("wingrock ") + WINGROCK_VERSION;
    r.provenance.case_toml = summary.value("case", std::string());
    return std::vector<datasets::Record>{std::move(r)};
  };
}

namespace {

// case.toml and settle.toml in the folder are the planned texts ("" == "" without a precursor).
bool planned_as(const CampaignCase& c, const fs::path& case_dir) {
  return read_text(case_dir / "case.toml") == c.case_toml && read_text(case_dir / "settle.toml") == c.settle_toml;
}

// The finished case's records when it is complete under this plan (record.h5 reads back, not empty).
std::optional<datasets::Campaign> complete_record(const CampaignCase& c, const fs::path& case_dir) {
  if (!fs::exists(case_dir / "record.h5") || !fs::exists(case_dir / "case.toml") || !planned_as(c, case_dir))
    return std::nullopt;
  try {
    datasets::Campaign done = datasets::read_campaign(case_dir / "record.h5");
    if (!done.records.empty()) return done;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

}  // namespace

bool case_complete(const CampaignCase& c, const fs::path& case_dir) { return complete_record(c, case_dir).has_value(); }

namespace {

// Prepares the folder of a case that is not complete; returns whether the solver can resume.
bool prepare_case(const CampaignCase& c, const fs::path& case_dir) {
  const fs::path planned = case_dir / "case.toml", settle = case_dir / "settle.toml";
  // A started case (case.toml written last) whose plan changed starts again from nothing.
  if (fs::exists(planned) && !planned_as(c, case_dir)) fs::remove_all(case_dir);
  fs::create_directories(case_dir);
  fs::remove(case_dir / "record.h5");
  if (!fs::exists(planned)) {
    if (c.settle_toml.empty()) fs::remove(settle);
    else write_text_atomically(settle, c.settle_toml);
    write_text_atomically(planned, c.case_toml);
  }
  return fs::exists(case_dir / "solve" / "checkpoint.h5");
}

int count_complete(const CampaignPlan& plan, const fs::path& dir) {
  int n = 0;
  for (const CampaignCase& c : plan.cases) n += case_complete(c, dir / "cases" / c.name) ? 1 : 0;
  return n;
}

// An exclusive advisory lock (flock) on DIR/campaign.lock for the life of the object, so a second
// campaign process on the same folder is refused instead of running the same cases into the same files.
// The kernel drops the lock when the process ends, however it ends (kill -9 included): no stale locks.
class FolderLock {
 public:
  explicit FolderLock(const fs::path& file) : fd_(::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)) {
    if (fd_ < 0) throw std::runtime_error("cannot open the campaign lock " + file.string() + ": " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      char holder[32] = {0};
      const ssize_t n = ::pread(fd_, holder, sizeof holder - 1, 0);
      ::close(fd_);
      std::string pid = n > 0 ? std::string(holder, static_cast<std::size_t>(n)) : std::string("?");
      while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
      throw std::runtime_error("the campaign folder " + file.parent_path().string() +
                               " is in use by another wingrock campaign (process " + pid + " holds " + file.string() +
                               "); wait for it to finish or stop it first");
    }
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
      // The pid is only for the message of a refused second process; the lock itself holds.
    }
  }
  ~FolderLock() { ::close(fd_); }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_;
};

}  // namespace

std::size_t write_campaign_store(const CampaignPlan& plan, const fs::path& dir) {
  datasets::Campaign store;
  store.description = plan.description;
  store.created_by = std::string("wingrock ") + WINGROCK_VERSION + " campaign";
  store.source = plan.source;
  store.manifest_toml = plan.resolved_toml;
  // Static points of one set and pitch angle become one phi sweep.
  std::map<std::string, std::vector<datasets::Record>> sweeps;
  for (const CampaignCase& c : plan.cases) {
    // Only cases complete under this plan: a record left by an older plan of the case is not its result.
    std::optional<datasets::Campaign> one = complete_record(c, dir / "cases" / c.name);
    if (!one) continue;
    for (datasets::Record& r : one->records) {
      if (c.kind == "static") {
        char theta[32];
        std::snprintf(theta, sizeof theta, "%.6g", c.theta * 180.0 / 3.14159265358979323846);
        sweeps["static_" + c.set + "_a" + theta].push_back(std::move(r));
      } else {
        store.records.push_back(std::move(r));
      }
    }
  }
  for (auto& [name, points] : sweeps) {
    std::sort(points.begin(), points.end(),
              [](const datasets::Record& a, const datasets::Record& b) { return a.column("phi")[0] < b.column("phi")[0]; });
    datasets::Record sweep = points.front();
    sweep.name = name;
    for (auto& col : sweep.columns) col.values.clear();
    for (const datasets::Record& p : points)
      for (std::size_t k = 0; k < sweep.columns.size(); ++k)
        sweep.columns[k].values.push_back(p.column(sweep.columns[k].name)[0]);
    sweep.provenance.case_toml = points.front().provenance.case_toml +
                                 "\n# The other points of this sweep differ only in flow.alpha_deg and flow.beta_deg "
                                 "(the rolled wing); their cases are in the campaign folder.\n";
    store.records.push_back(std::move(sweep));
  }
  std::sort(store.records.begin(), store.records.end(),
            [](const datasets::Record& a, const datasets::Record& b) { return a.name < b.name; });
  datasets::write_campaign(dir / "campaign.h5", store);
  return store.records.size();
}

std::vector<std::size_t> start_order(const CampaignPlan& plan) {
  std::vector<std::size_t> order(plan.cases.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const CampaignCase &x = plan.cases[a], &y = plan.cases[b];
    return x.priority != y.priority ? x.priority > y.priority : x.cost > y.cost;
  });
  return order;
}

CampaignRunSummary run_campaign(const CampaignPlan& plan, const fs::path& dir, const CaseRunner& runner, MpiSession& mpi,
                                const CommandContext& context) {
  CampaignRunSummary summary;
  summary.cases = static_cast<int>(plan.cases.size());
  std::unique_ptr<FolderLock> lock;
  if (mpi.rank() == 0) {
    fs::create_directories(dir / "cases");
    lock = std::make_unique<FolderLock>(dir / "campaign.lock");
    write_text_atomically(dir / "campaign.toml", plan.resolved_toml);
  }
  mpi.barrier();
  // SIGINT/SIGTERM from here on only raise a flag: the running case stops at its next step with its
  // checkpoint kept, and no further case starts (each case's own guard nests inside this one).
  InterruptGuard guard;

  std::vector<std::size_t> order = start_order(plan);

  int skipped = 0, ran = 0, failed = 0;
  std::vector<std::string> failures;
  const auto start = std::chrono::steady_clock::now();
  bool interrupted = false;
  std::string interruption;
  for (std::int64_t i = mpi.next_index(); i < static_cast<std::int64_t>(order.size()); i = mpi.next_index()) {
    if (InterruptGuard::requested()) {
      interrupted = true;
      interruption = "interrupted between cases (rerun to continue)";
      break;
    }
    const CampaignCase& c = plan.cases[order[static_cast<std::size_t>(i)]];
    const fs::path case_dir = dir / "cases" / c.name;
    if (case_complete(c, case_dir)) {
      ++skipped;
      continue;
    }
    // A failure under this plan is not retried by itself; a changed plan (case or precursor) is a new case.
    if (fs::exists(case_dir / "failed.txt") && fs::exists(case_dir / "case.toml") && planned_as(c, case_dir)) {
      ++failed;
      failures.push_back(c.name + ": " + read_text(case_dir / "failed.txt") + " (earlier run; remove failed.txt to retry)");
      continue;
    }
    const bool resume = prepare_case(c, case_dir);
    if (!context.quiet)
      context.err << ("campaign: " + std::string(resume ? "resuming " : "starting ") + c.name +
                      (mpi.size() > 1 ? " on rank " + std::to_string(mpi.rank()) : std::string()) + "\n");
    const auto case_start = std::chrono::steady_clock::now();
    try {
      std::vector<datasets::Record> records = runner(c, case_dir, resume);
      datasets::Campaign one;
      one.created_by = std::string("wingrock ") + WINGROCK_VERSION + " campaign";
      one.source = plan.source;
      one.records = std::move(records);
      datasets::write_campaign(case_dir / "record.h5", one);
      ++ran;
    } catch (const CampaignInterrupted& e) {
      interrupted = true;
      interruption = e.what();
      break;
    } catch (const std::exception& e) {
      if (InterruptGuard::requested()) {  // failed because it was stopped: not a result, resumed on the rerun
        interrupted = true;
        interruption = "case " + c.name + " stopped by a signal (" + e.what() + "); rerun to resume";
        break;
      }
      write_text_atomically(case_dir / "failed.txt", e.what());
      ++failed;
      failures.push_back(c.name + ": " + e.what());
      if (!context.quiet) context.err << ("campaign: case " + c.name + " FAILED: " + e.what() + "\n");
      continue;
    }
    if (!context.quiet) {
      const double case_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - case_start).count();
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const int done = count_complete(plan, dir);
      const int left = summary.cases - done;
      const double per_case = ran > 0 ? elapsed / ran : 0.0;
      std::ostringstream line;  // composed first: one write, so the lines of several ranks do not interleave
      line << "campaign: " << c.name << " done in " << format_duration(case_s) << "; " << done << "/" << summary.cases
           << " complete, " << left << " left"
           << (left > 0 && ran > 0 ? ", about " + format_duration(per_case * left / std::max(1, mpi.size())) + " to go"
                                   : std::string())
           << "\n";
      context.err << line.str();
    }
    if (mpi.rank() == 0) write_campaign_store(plan, dir);
  }
  if (interrupted) {
    // The other ranks finish their current case; this rank stops taking new ones. The store stays valid.
    throw std::runtime_error(interruption);
  }
  mpi.barrier();
  summary.completed_before = static_cast<int>(mpi.sum(skipped));
  summary.ran = static_cast<int>(mpi.sum(ran));
  summary.failed = static_cast<int>(mpi.sum(failed));
  summary.failures = failures;
  if (mpi.rank() == 0) write_campaign_store(plan, dir);
  return summary;
}

}  // namespace wingrock::cli
