#pragma once
// A cut graph: interior edges along which a connected, orientable triangle mesh is cut open
// into a topological disc, passing through prescribed vertices (the cones of a flattening).
// The first step of a cone flattening (doc/flattening.md): every cone must lie on the disc's
// boundary, where the layout may turn by its angle, and the 2g homology generators and the
// boundary loops must be joined so that one boundary curve remains.
//
// Construction (tree–cotree, Eppstein 2003, with the pruning of Erickson & Whittlesey):
//   1. T: a shortest-path tree (edge lengths) grown from every boundary vertex at once, or
//      from the first required vertex of a closed mesh (vertex 0 without any);
//   2. a spanning tree of the triangles across interior edges not in T (the cotree);
//   3. cut = T ∪ the interior edges in neither tree (2g + b − 1 of them, b boundary loops);
//      cutting along any set whose uncut interior edges span the triangles gives a disc;
//   4. pruning: an uncut-able leaf (a cut edge whose end vertex has no other cut or boundary
//      edge) is glued back unless that vertex is required; the disc stays a disc.
// What is left: each required vertex joined by shortest paths in T towards the root or the
// boundary, plus the generators. Cuts are edges of the input mesh; nothing is remeshed.
//   5. optionally (WedgeLimit), slits: a wedge of an interior vertex on the cut that would
//      open wider than a limit in the flattened metric gets one-edge cuts ending at a vertex
//      off the cut, which split it into narrower wedges (see WedgeLimit).
//
// Wedges: cutting splits a vertex into the sectors of its triangle fan between consecutive
// cut (or boundary) edges. Each triangle corner belongs to one wedge; the cut mesh has one
// vertex per wedge (the `vt` of a UV layout).
#include <array>
#include <limits>
#include <vector>

#include "fem/surface_mesh.hpp"
#include "fem/topology.hpp"

namespace madcones::fem {

struct CutGraph {
    std::vector<char> cut;            // per edge of the Topology: 1 if an interior edge is cut
    std::vector<int> corner_wedge;    // wedge of corner (t, c) at index 3t + c
    std::vector<int> wedge_vertex;    // wedge → mesh vertex
    int num_cut_edges = 0;
    int num_wedges() const { return static_cast<int>(wedge_vertex.size()); }
    // The cut mesh: triangle t with corner c at wedge corner_wedge[3t + c].
    Triangles cut_triangles() const;
    // The cut edges as vertex pairs (v0 < v1) of the mesh `topology` describes, in edge order.
    std::vector<std::array<int, 2>> seams(const Topology& topology) const;
};

// Why slits: the disc's boundary turns by π − α at a wedge of angle α. A strongly negative
// cone (elephant's have angles up to 13.5 rad, more than two turns) on one cut edge has one
// wedge wider than 2π, where the boundary curve winds over itself, and a harmonic extension
// inside such a curve cannot wind with it (it lays the fan out one turn short). Split into
// wedges below max_angle, every corner of the boundary curve is locally embedded. A slit's
// far end is a wedge of angle 2π: a plain slit, which harmonic extension handles.
struct WedgeLimit {
    // Per triangle corner (index 3t + c), its angle in the flattened metric; a wedge's angle
    // is the sum over its corners. (A layout that fixes the angle sums through a Laplacian,
    // Σθ − (L u), knows each corner's share: L u is a sum over corners.)
    std::vector<double> corner_angle;
    double max_angle = 0;
    // A wedge of several corners whose mean corner angle exceeds this is split too: its
    // triangles are nearly flat at the vertex, which a harmonic extension cannot reproduce,
    // while a wedge of one corner is a triangle whose three vertices lie on the boundary
    // curve, laid out exactly as the curve prescribes.
    double max_mean_corner_angle = std::numeric_limits<double>::infinity();
};

// Throws std::invalid_argument if the mesh is not a connected orientable manifold, or if a
// required vertex is out of range. `required` may be empty (a disc needs no cut; a closed
// genus-0 mesh then keeps no cut and is no disc: flattening needs a cone there anyway).
CutGraph make_cut_graph(const SurfaceMesh& mesh, const Topology& topology, const std::vector<int>& required,
                        const WedgeLimit* limit = nullptr);

}  // namespace madcones::fem
