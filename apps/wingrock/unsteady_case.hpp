#pragma once
// The unsteady part of a case file (docs/case-file.md): [time], [component.<name>], [motion.<node>],
// [overset] and the unsteady [output] keys, declared in the same option table as the steady keys and
// mapped onto fullorder::UnsteadyOptions, the motion tree specs and the component meshes.
//
// A case is unsteady when time.steps is given. Its grid is either the single [mesh] (moved rigidly by the
// motion node mesh.motion, or fixed) or the [component.<name>] tables (overset: the first component in
// the file is the background, the others lie inside it; each is attached to a motion node by
// component.<name>.motion). Composite patch names are "<component>:<patch>"; boundary tables for them
// are [boundary."<component>:<patch>"]. Defaults: walls slip/no-slip, the far field of the first
// component farfield, the outer boundary of every other component overset.
//
// Errors are UsageError naming the file, line and key: a component outside the background (found by the
// first overset assembly; `solve` reports it with the component's table), a loop in the motion tree, a
// free_roll node without inertia, a law parameter given for another law, a time step given twice or not
// at all.

#include <filesystem>
#include <string>
#include <vector>

#include "wingrock/fullorder/motion_tree.hpp"
#include "wingrock/fullorder/unsteady_simulation.hpp"
#include "wingrock/option_table.hpp"

namespace wingrock::cli {

struct SolveCase;

struct ComponentCase {
  std::string name;
  std::string generator;  // delta_wing, delta_flap, background, box, cgns
  std::string motion;     // motion node, "" = fixed
};

struct UnsteadyCase {
  bool enabled = false;                  // time.steps given
  fullorder::UnsteadyOptions options;    // dual time, steps, overset, reference, record node
  std::vector<fullorder::MotionNodeSpec> motion;
  std::vector<ComponentCase> components;  // empty: the single [mesh] as component "mesh"
  std::string mesh_motion;                // mesh.motion of a single-mesh case
  std::string record_kind;                // static, forced, rotary, free (output.record_kind resolved)
  std::string record_name;                // the campaign record
  std::filesystem::path campaign_path;    // absolute or relative to the working directory
  int snapshot_interval = 0;              // steps; 0 = only the final state
  int checkpoint_interval = 0;            // steps; 0 = only at the end
  int progress_interval = 1;              // steps
  std::filesystem::path initial_state;    // time.initial_state resolved; empty = the free stream
  bool overset() const { return components.size() > 1; }
};

// Declares the unsteady options (called once by the case table).
void declare_unsteady_options(OptionTable& table);
// Section paragraphs of docs/case-file.md for the unsteady tables.
void add_unsteady_section_intros(std::map<std::string, std::string>& sections);
// Keys of the [mesh] table that every generator accepts (mesh.motion).
bool is_mesh_motion_key(const std::string& key);

// Maps the loaded options onto c.unsteady (after the steady part: free stream and reference are known).
// Throws UsageError naming the key.
void finish_unsteady_case(SolveCase& c);

// The component meshes of an unsteady case (the single [mesh] as component "mesh"). Throws UsageError
// naming the component's key.
std::vector<fullorder::UnsteadyComponent> build_unsteady_components(SolveCase& c);
// The composite patch names of the components (for resolve_boundaries), in composite order.
std::vector<std::string> composite_patch_names(const std::vector<fullorder::UnsteadyComponent>& components);
// Default condition of a composite patch "<component>:<patch>" (empty: none).
std::string default_component_kind(const SolveCase& c, const std::string& patch);

// The motion tree of the case. Throws UsageError naming the key (loops, unknown parents, free motion
// without inertia).
fullorder::MotionTree build_motion_tree(const SolveCase& c);

// The whole simulation (components built, boundaries resolved into c). Throws UsageError naming the key
// for bad input, including a component outside the background.
std::unique_ptr<fullorder::UnsteadySimulation> build_unsteady_simulation(SolveCase& c);

}  // namespace wingrock::cli
