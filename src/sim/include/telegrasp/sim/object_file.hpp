// Objects for the Bullet world from files: an object URDF (the YCB and pybullet object descriptions in
// ../shared/reference/objects load as they are), an OBJ or an STL mesh.
//
// Every mesh part (an OBJ `o` group — a V-HACD convex piece —, an STL solid) becomes one convex piece
// (the hull of its vertices). URDF: every link joined to the root by fixed joints is merged into one
// rigid object (link origins composed through the joints; collision origins and mesh scales applied;
// box, cylinder and sphere geometries as primitives); the mass is the sum of the links' <inertial>
// masses (a URDF with mass 0 is a static object, like pybullet's tray). <visual> is ignored (the
// copied YCB URDFs point at visual meshes that are absent); so is pybullet's <contact> block.
// The object frame O is the file's frame (mesh origins are not centred: see ../shared MANIFEST).
#pragma once

#include <filesystem>
#include <optional>

#include "telegrasp/sim/sim_world.hpp"

namespace telegrasp {

/// Loads an object from a .urdf, .obj or .stl file. mass_kg overrides the file's mass (OBJ/STL have
/// none: default 0.1 kg). Throws ModelError naming the file (and the link or mesh) on any problem:
/// missing file, unreadable mesh, a moving joint, no collision geometry, non-finite values.
SimObject load_object_file(const std::filesystem::path& path, std::optional<double> mass_kg = std::nullopt);

}  // namespace telegrasp
