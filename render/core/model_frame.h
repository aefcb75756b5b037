// model_frame: which way a model stands and which side is its front, so that the default view
// of any mesh is upright and shows its front three-quarter view.
//
// Meshes come Y-up (OBJ, glTF, Maya) or Z-up (Blender, CAD, OpenSubdiv's pawn and car), and
// few say so. The display frame of the renderer is Y-up with the front facing +Z; a ModelFrame
// is the rotation from the model's coordinates into it. It is applied to the control points
// before subdivision (Catmull-Clark commutes with rotations), so the ground, the key light and
// the environment map stay where they are, and curvature is unchanged.
//
// The automatic rule (documented in docs/RENDERING.md, "Framing"), first that applies:
//   1. flat model: an axis whose extent is under 5% of the largest is up (a sheet is seen from
//      above its normal);
//   2. resting on a coordinate plane: exactly one axis whose minimum lies within [-1%, +5%] of the
//      bounding-box diagonal from 0 while the box extends well above it (the Z-up convention of
//      CAD and Blender exports: the model stands on z = 0);
//   3. an open rim: the mesh's boundary (at least a quarter of the box's edge sum long) lies
//      within 10% of the extent at one end of an axis: that end is down (a helmet, bell or dome
//      stands on its opening; OpenSubdiv's helmet was stood on its crest before this rule);
//   4. a flat base: the signed axis whose outermost faces, with normals within 20 degrees of it,
//      hold the most area (at least 2% of the total and twice what -Y holds) points down; when
//      that end is a ring (no face over the footprint's centre: the rim around a bowl's cavity)
//      and the other end of the axis is a disc with at least half its area, the disc is the
//      foot and points down;
//   5. rotational symmetry: two extents equal within 1% and the third 10% different: that axis;
//   6. otherwise +Y (the OBJ/glTF convention).
// The reason (ModelFrame::reason) names the rule that decided, which render, sheet, prt and the
// viewer print ("framing: up -y, front +z (open rim at +y: ...)").
// Front (after up): when one horizontal extent is at least 15% longer than the other, the end of
// that long axis whose half has the higher area-weighted mean height (heads and cabins stand
// higher than tails and bonnets; Spot faces -Z); else the convention: +Z for Y-up models,
// -Y for Z-up ones (Blender's front view), +Z otherwise.
#pragma once

#include "mesh/mesh.h"

#include <glm/glm.hpp>

#include <string>

namespace subdiv::render {

//! Up axis choice: the sign is part of the axis ("-z": the model hangs from its base).
enum class UpAxis { Auto, PosX, NegX, PosY, NegY, PosZ, NegZ };

//! \brief "x|y|z|-x|-y|-z|+x|+y|+z|auto" (case-insensitive).
//! \throw std::invalid_argument naming the accepted values
UpAxis parse_up_axis(const std::string& text);
//! The help text of the `--up` option of render, sheet, prt and the viewer.
extern const char* const kUpAxisHelp;

//! \brief "+z", "-y", ..., "auto".
std::string up_axis_name(UpAxis axis);

struct ModelFrame {
  glm::dmat3 rotation{1.0};  //!< model -> display frame (columns: images of the model's axes)
  UpAxis up = UpAxis::PosY;  //!< the model's up (never Auto)
  UpAxis front = UpAxis::PosZ;
  std::string reason;  //!< which rule chose up and front ("flat base", "convention", "--up")

  bool is_identity() const { return up == UpAxis::PosY && front == UpAxis::PosZ; }
  //! "up +z (resting on z = 0), front -y (convention)".
  std::string describe() const;
};

//! \brief The frame of `mesh`: `up` as given (front by the rule above), or both by the rule.
//! \pre the mesh has at least one vertex
ModelFrame model_frame(const Mesh& mesh, UpAxis up = UpAxis::Auto);

//! \brief Rotates the mesh's points into the display frame (tags unchanged).
void apply_model_frame(Mesh& mesh, const ModelFrame& frame);

}  // namespace subdiv::render
