#pragma once
// Local repair of a layout with flipped triangles (doc/flattening.md §4c): the UV vertices
// near the flips (inside a few rings of them, never on the layout's boundary, so cone angles
// and seams stay as they are) are placed again as the solution of a Tutte-style system with
// positive weights — Floater's mean-value weights, with the angles and edge lengths of the
// scaled metric e^{(u_i+u_j)/2}ℓ (the mesh's angles in a triangle the scaled lengths make degenerate). Positive weights cannot fold a patch whose
// outline is convex (Tutte, Floater); around a flip the outline is a small piece of a valid
// layout and usually close enough. The region grows until no flip is left or a limit is hit.
// Then, one at a time, an interior UV vertex of a triangle still flipped moves to the centre of
// its star's kernel, where all its triangles are positive, if that kernel is not empty.
// Where a patch is embedded, every angle sum inside it is 2π again — or off by a whole turn
// where a fan winds round a strong cone (measure_layout tells).
#include "fem/geometry.hpp"
#include "problems/flattening/cone_layout.hpp"

namespace madcones::problems {

struct UntangleReport {
    int flipped_before = 0, flipped_after = 0;
    int rings = 0;       // of the last region tried
    int moved = 0;       // UV vertices placed again
};

UntangleReport untangle_flips(const fem::MeshGeometry& geometry, const fem::Vector& log_scale, ConeLayout& layout,
                              int max_rings = 16);

}  // namespace madcones::problems
