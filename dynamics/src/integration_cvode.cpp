#include "integration_cvode.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <stdexcept>

#include <arkode/arkode_erkstep.h>
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <sunnonlinsol/sunnonlinsol_newton.h>

namespace wingrock::dynamics::internal {
namespace {

using ConstMap = Eigen::Map<const Eigen::VectorXd>;
using Map = Eigen::Map<Eigen::VectorXd>;

std::string flag_name(int flag, bool arkode = false) {
  char* name = arkode ? ERKStepGetReturnFlagName(flag) : CVodeGetReturnFlagName(flag);  // malloc'ed
  std::string result = name ? name : "unknown";
  std::free(name);
  return result + " (" + std::to_string(flag) + ")";
}

}  // namespace

// Everything CVODE's callbacks see. Sized once; the callbacks map N_Vector data in place.
struct CvodeIntegrator::State {
  const DynamicalSystem* system = nullptr;
  IntegratorOptions options;
  int n = 0;
  int peak_component = 1;
  Vector lambda;
  Vector scratch;         // f_0 evaluation for kPeakRateFromRhs
  std::string callback_error;  // exception message caught in a callback
  std::string cvode_error;     // last message from CVODE's error handler

  SUNContext context = nullptr;
  N_Vector y = nullptr;
  N_Vector dense = nullptr;  // interpolated samples
  SUNMatrix jacobian = nullptr;
  SUNLinearSolver linear_solver = nullptr;
  SUNNonlinearSolver nonlinear_solver = nullptr;
  void* cvode = nullptr;
  void* erk = nullptr;  // ARKODE ERKStep memory for IntegrationMethod::explicit_rk (cvode stays null)

  ~State() {
    if (cvode) CVodeFree(&cvode);
    if (erk) ERKStepFree(&erk);
    if (nonlinear_solver) SUNNonlinSolFree(nonlinear_solver);
    if (linear_solver) SUNLinSolFree(linear_solver);
    if (jacobian) SUNMatDestroy(jacobian);
    if (dense) N_VDestroy(dense);
    if (y) N_VDestroy(y);
    if (context) SUNContext_Free(&context);
  }

  void check(int flag, const char* call) const {
    if (flag < 0)
      throw std::runtime_error(std::string(erk ? "ARKODE" : "CVODE") + " setup: " + call + " returned " +
                               flag_name(flag, erk != nullptr));
  }
  std::string name(int flag) const { return flag_name(flag, erk != nullptr); }

  // The calls of run() that differ between CVODE and ERKStep (same flags: *_ROOT_RETURN = 2,
  // *_TSTOP_RETURN = 1, errors < 0).
  int reinit() {
    if (!erk) return CVodeReInit(cvode, 0.0, y);
    if (const int flag = ERKStepReInit(erk, &State::rhs, 0.0, y); flag < 0) return flag;
    return ERKStepRootInit(erk, 1, &State::root);
  }
  int set_stop_time(double t) { return erk ? ERKStepSetStopTime(erk, t) : CVodeSetStopTime(cvode, t); }
  int num_steps(long* steps) { return erk ? ERKStepGetNumSteps(erk, steps) : CVodeGetNumSteps(cvode, steps); }
  int one_step(double t_end, double* t) {
    return erk ? ERKStepEvolve(erk, t_end, y, t, ARK_ONE_STEP) : CVode(cvode, t_end, y, t, CV_ONE_STEP);
  }
  int root_info(int* direction) { return erk ? ERKStepGetRootInfo(erk, direction) : CVodeGetRootInfo(cvode, direction); }
  int dky(double t, N_Vector out) { return erk ? ERKStepGetDky(erk, t, 0, out) : CVodeGetDky(cvode, t, 0, out); }

  static int rhs(realtype, N_Vector y, N_Vector ydot, void* data) {
    auto* s = static_cast<State*>(data);
    try {
      ConstMap x(N_VGetArrayPointer(y), s->n);
      Map f(N_VGetArrayPointer(ydot), s->n);
      s->system->rhs(x, s->lambda, f);
      return f.allFinite() ? 0 : 1;  // recoverable: CVODE retries with a smaller step
    } catch (const std::exception& e) {
      s->callback_error = std::string("rhs threw: ") + e.what();
    } catch (...) {
      s->callback_error = "rhs threw an unknown exception";
    }
    return -1;
  }

  static int jac(realtype, N_Vector y, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector, N_Vector) {
    auto* s = static_cast<State*>(data);
    try {
      ConstMap x(N_VGetArrayPointer(y), s->n);
      // Dense SUNMatrix storage is column-major with leading dimension = rows, as Eigen's default.
      Eigen::Map<Eigen::MatrixXd> fx(SM_DATA_D(J), s->n, s->n);
      s->system->jacobian(x, s->lambda, fx);
      return fx.allFinite() ? 0 : 1;
    } catch (const std::exception& e) {
      s->callback_error = std::string("jacobian threw: ") + e.what();
    } catch (...) {
      s->callback_error = "jacobian threw an unknown exception";
    }
    return -1;
  }

  static int root(realtype, N_Vector y, realtype* g, void* data) {
    auto* s = static_cast<State*>(data);
    const double* x = N_VGetArrayPointer(y);
    if (s->peak_component >= 0) {
      g[0] = x[s->peak_component];
      return 0;
    }
    try {
      s->system->rhs(ConstMap(x, s->n), s->lambda, s->scratch);
      g[0] = s->scratch[0];
      return 0;
    } catch (const std::exception& e) {
      s->callback_error = std::string("rhs threw in the peak root function: ") + e.what();
    } catch (...) {
      s->callback_error = "rhs threw an unknown exception in the peak root function";
    }
    return -1;
  }

  static void error_handler(int code, const char* module, const char* function, char* message, void* data) {
    if (code > 0) return;  // warnings are not failures; keep them off stderr
    auto* s = static_cast<State*>(data);
    s->cvode_error = std::string(module ? module : "CVODE") + "::" + (function ? function : "?") + ": " +
                     (message ? message : "");
  }
};

CvodeIntegrator::CvodeIntegrator(const DynamicalSystem& system, const IntegratorOptions& options,
                                 int peak_rate_component)
    : state_(std::make_unique<State>()) {
  if (const std::string problem = options.validate(); !problem.empty())
    throw std::invalid_argument("IntegratorOptions: " + problem);
  const int n = system.dimension();
  if (n <= 0) throw std::invalid_argument("integrate: system dimension must be > 0");
  if (peak_rate_component != kPeakRateFromRhs && (peak_rate_component < 0 || peak_rate_component >= n))
    throw std::invalid_argument("integrate: peak_rate_component = " + std::to_string(peak_rate_component) +
                                " must be in [0, " + std::to_string(n) + ") or kPeakRateFromRhs");
  State& s = *state_;
  s.system = &system;
  s.options = options;
  s.n = n;
  s.peak_component = peak_rate_component;
  s.scratch.setZero(n);
  s.lambda.setZero(static_cast<Eigen::Index>(system.parameters().size()));

  s.check(SUNContext_Create(nullptr, &s.context), "SUNContext_Create");
  s.y = N_VNew_Serial(n, s.context);
  if (!s.y) throw std::runtime_error("CVODE setup: N_VNew_Serial failed");
  N_VConst(0.0, s.y);
  // Fused vector operations (one pass for the linear combinations of RK stages and BDF history);
  // clones, made by the integrators for their work vectors, inherit the setting.
  s.check(N_VEnableFusedOps_Serial(s.y, SUNTRUE), "N_VEnableFusedOps_Serial");
  s.dense = N_VClone(s.y);
  if (!s.dense) throw std::runtime_error("CVODE setup: N_VClone failed");
  if (options.method == IntegrationMethod::explicit_rk) {
    s.erk = ERKStepCreate(&State::rhs, 0.0, s.y, s.context);
    if (!s.erk) throw std::runtime_error("ARKODE setup: ERKStepCreate failed");
    s.check(ERKStepSetErrHandlerFn(s.erk, &State::error_handler, &s), "ERKStepSetErrHandlerFn");
    s.check(ERKStepSetUserData(s.erk, &s), "ERKStepSetUserData");
    s.check(ERKStepSStolerances(s.erk, options.relative_tolerance, options.absolute_tolerance),
            "ERKStepSStolerances");
    s.check(ERKStepSetTableNum(s.erk, ARKODE_DORMAND_PRINCE_7_4_5), "ERKStepSetTableNum");
    // Cubic Hermite dense output (step end values and slopes, no extra rhs calls): ARKODE's default
    // degree 5 costs two more rhs evaluations per step with output, a third of a 60 s rig run; peak
    // values from the cubic stay within ~1e-6 relative of the exact amplitude at rtol 1e-6.
    s.check(ERKStepSetInterpolantDegree(s.erk, 3), "ERKStepSetInterpolantDegree");
    s.check(ERKStepSetMaxNumSteps(s.erk, options.max_steps), "ERKStepSetMaxNumSteps");
    if (options.max_step > 0.0) s.check(ERKStepSetMaxStep(s.erk, options.max_step), "ERKStepSetMaxStep");
    s.check(ERKStepRootInit(s.erk, 1, &State::root), "ERKStepRootInit");
    s.check(ERKStepSetNoInactiveRootWarn(s.erk), "ERKStepSetNoInactiveRootWarn");
    return;
  }
  const bool bdf = options.method == IntegrationMethod::bdf;
  s.cvode = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, s.context);
  if (!s.cvode) throw std::runtime_error("CVODE setup: CVodeCreate failed");
  s.check(CVodeSetErrHandlerFn(s.cvode, &State::error_handler, &s), "CVodeSetErrHandlerFn");
  s.check(CVodeInit(s.cvode, &State::rhs, 0.0, s.y), "CVodeInit");
  s.check(CVodeSetUserData(s.cvode, &s), "CVodeSetUserData");
  s.check(CVodeSStolerances(s.cvode, options.relative_tolerance, options.absolute_tolerance),
          "CVodeSStolerances");
  s.check(CVodeSetMaxNumSteps(s.cvode, options.max_steps), "CVodeSetMaxNumSteps");
  if (options.max_step > 0.0) s.check(CVodeSetMaxStep(s.cvode, options.max_step), "CVodeSetMaxStep");

  NonlinearSolverKind kind = options.nonlinear_solver;
  if (kind == NonlinearSolverKind::automatic) kind = bdf ? NonlinearSolverKind::newton : NonlinearSolverKind::fixed_point;
  if (kind == NonlinearSolverKind::newton) {
    s.nonlinear_solver = SUNNonlinSol_Newton(s.y, s.context);
    if (!s.nonlinear_solver) throw std::runtime_error("CVODE setup: SUNNonlinSol_Newton failed");
    s.check(CVodeSetNonlinearSolver(s.cvode, s.nonlinear_solver), "CVodeSetNonlinearSolver");
    s.jacobian = SUNDenseMatrix(n, n, s.context);
    if (!s.jacobian) throw std::runtime_error("CVODE setup: SUNDenseMatrix failed");
    s.linear_solver = SUNLinSol_Dense(s.y, s.jacobian, s.context);
    if (!s.linear_solver) throw std::runtime_error("CVODE setup: SUNLinSol_Dense failed");
    s.check(CVodeSetLinearSolver(s.cvode, s.linear_solver, s.jacobian), "CVodeSetLinearSolver");
    s.check(CVodeSetJacFn(s.cvode, &State::jac), "CVodeSetJacFn");
  } else {
    s.nonlinear_solver = SUNNonlinSol_FixedPoint(s.y, 0, s.context);
    if (!s.nonlinear_solver) throw std::runtime_error("CVODE setup: SUNNonlinSol_FixedPoint failed");
    s.check(CVodeSetNonlinearSolver(s.cvode, s.nonlinear_solver), "CVodeSetNonlinearSolver");
  }
  s.check(CVodeRootInit(s.cvode, 1, &State::root), "CVodeRootInit");
  s.check(CVodeSetNoInactiveRootWarn(s.cvode), "CVodeSetNoInactiveRootWarn");
}

CvodeIntegrator::~CvodeIntegrator() = default;

Trajectory CvodeIntegrator::run(ConstVectorRef x0, ConstVectorRef lambda, double t_end) {
  State& s = *state_;
  if (x0.size() != s.n)
    throw std::invalid_argument("integrate: x0 has " + std::to_string(x0.size()) + " entries, the system " +
                                std::to_string(s.n));
  if (lambda.size() != s.lambda.size())
    throw std::invalid_argument("integrate: lambda has " + std::to_string(lambda.size()) +
                                " entries, the system " + std::to_string(s.lambda.size()) + " parameters");
  if (!(t_end > 0.0) || !std::isfinite(t_end))
    throw std::invalid_argument("integrate: t_end = " + std::to_string(t_end) + " must be finite and > 0");
  if (!x0.allFinite()) throw std::invalid_argument("integrate: x0 is not finite");

  s.lambda = lambda;
  s.callback_error.clear();
  s.cvode_error.clear();
  Map(N_VGetArrayPointer(s.y), s.n) = x0;

  Trajectory out;
  auto fail = [&](const std::string& what) {
    out.completed = false;
    out.message = what;
    if (!s.callback_error.empty()) out.message += ": " + s.callback_error;
    else if (!s.cvode_error.empty()) out.message += ": " + s.cvode_error;
    return std::move(out);
  };
  // Re-initialisation restores the state of a fresh instance (history, step size, counters, Jacobian
  // age), so results do not depend on earlier runs.
  if (const int init = s.reinit(); init < 0) return fail("re-initialisation returned " + s.name(init));
  if (const int flag = s.set_stop_time(t_end); flag < 0) return fail("setting the stop time returned " + s.name(flag));

  const double dt = s.options.output_interval;
  if (dt > 0.0) {
    // Reserve up to ~1M samples; a finer grid grows as usual instead of failing up front.
    const auto samples = static_cast<std::size_t>(std::min(std::ceil(t_end / dt) + 1.0, 1048576.0));
    out.times.reserve(samples);
    out.states.reserve(samples);
  }
  out.times.push_back(0.0);
  out.states.emplace_back(x0);

  const double* y = N_VGetArrayPointer(s.y);
  const ConstMap ymap(y, s.n);
  const ConstMap dense(N_VGetArrayPointer(s.dense), s.n);
  // Sampled output: CVODE steps freely (CV_ONE_STEP) and the samples k * dt (no accumulated roundoff;
  // the last is t_end itself) inside each completed step come from its interpolant (CVodeGetDky), the
  // same polynomial CV_NORMAL would use, without one CVode call and root check per sample.
  long output_index = 1;
  bool output_done = false;
  auto output_time = [&](long k) {
    const double t_out = std::min(static_cast<double>(k) * dt, t_end);
    return t_end - t_out <= 1e-12 * t_end ? t_end : t_out;
  };
  auto emit_samples = [&](double t_reached) -> int {
    while (!output_done) {
      const double t_out = output_time(output_index);
      if (t_out > t_reached) return 0;
      if (t_out == t_reached) {
        out.times.push_back(t_out);
        out.states.emplace_back(ymap);
      } else {
        if (const int flag = s.dky(t_out, s.dense); flag < 0) return flag;
        out.times.push_back(t_out);
        out.states.emplace_back(dense);
      }
      output_done = t_out >= t_end;
      ++output_index;
    }
    return 0;
  };

  double t = 0.0;
  while (true) {
    long steps = 0;
    if (const int info = s.num_steps(&steps); info < 0) return fail("counting steps returned " + s.name(info));
    if (steps >= s.options.max_steps)
      return fail("max_steps = " + std::to_string(s.options.max_steps) + " reached at t = " + std::to_string(t));
    const int flag = s.one_step(t_end, &t);
    if (flag < 0)
      return fail(std::string(s.erk ? "ERKStepEvolve" : "CVode") + " returned " + s.name(flag) + " at t = " +
                  std::to_string(t));
    const bool at_end = flag == CV_TSTOP_RETURN || t >= t_end;
    if (flag == CV_ROOT_RETURN) {
      int direction = 0;
      if (const int info = s.root_info(&direction); info < 0) return fail("root info returned " + s.name(info));
      // The returned state is CVODE's interpolant at the located root time.
      if (direction < 0) {
        out.peak_times.push_back(t);
        out.peak_values.push_back(y[0]);
      } else if (direction > 0) {
        out.trough_times.push_back(t);
        out.trough_values.push_back(y[0]);
      }
    }
    if (dt > 0.0) {
      if (const int info = emit_samples(t); info < 0)
        return fail("dense output returned " + s.name(info) + " at t = " + std::to_string(t));
    } else if (flag != CV_ROOT_RETURN || at_end) {
      out.times.push_back(t);
      out.states.emplace_back(ymap);
    }
    if (at_end) break;
  }
  out.completed = true;
  return out;
}

}  // namespace wingrock::dynamics::internal
