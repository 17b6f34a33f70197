#pragma once
// A strict structural check of an ASCII PLY file, run before OpenMesh reads it.
//
// OpenMesh's ASCII PLY reader trusts the file: on a damaged one (a vertex line with a missing
// value, a face list starting early) it reads state it did not initialise and, in about one
// run in four, never returns. So madcones walks the file first, exactly as its header
// declares it — every element's every line, scalar properties one number each, list
// properties a count and that many numbers, integers where the type is an integer — and
// refuses any mismatch with one line naming it. Binary PLY is left to OpenMesh (its reads are
// bounded by the byte counts).
#include <filesystem>

namespace madcones::io {

// Throws MeshInputError(path, "line N: …") if an ASCII PLY file's body does not match its
// header; does nothing for binary PLY (or anything without an ASCII PLY header).
void check_ascii_ply_structure(const std::filesystem::path& path);

}  // namespace madcones::io
