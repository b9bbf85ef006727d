#include "wingrock/fullorder/flap_mesh.hpp"

namespace wingrock::fullorder {

FlapSide parse_flap_side(std::string_view name) {
  if (name == "port") return FlapSide::port;
  if (name == "starboard") return FlapSide::starboard;
  throw MeshError("flap side '" + std::string(name) + "': expected port or starboard");
}

const char* to_string(FlapSide side) { return side == FlapSide::port ? "port" : "starboard"; }

std::string FlapMeshSpec::validate() const { return "flap_mesh: not implemented yet"; }
double flap_half_thickness(const DeltaWingSpec&, double) { return 0.0; }
double flap_wetted_area(const DeltaWingSpec&) { return 0.0; }
RigidTransform flap_hinge_pose(const DeltaWingSpec&, FlapSide) { return {}; }
Mesh flap_mesh(const FlapMeshSpec& spec) { throw MeshError(spec.validate()); }

}  // namespace wingrock::fullorder
