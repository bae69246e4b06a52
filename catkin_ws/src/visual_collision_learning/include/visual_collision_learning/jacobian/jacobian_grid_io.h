#pragma once

#include "visual_collision_learning/jacobian/jacobian_grid.h"

#include <stdexcept>
#include <string>

namespace visual_collision_learning {
namespace jacobian {

/// A Jacobian grid file could not be read: what() reads "jacobian grid file '<path>': <problem>".
class JacobianGridFileError : public std::runtime_error {
 public:
  JacobianGridFileError(const std::string& path, const std::string& problem)
      : std::runtime_error("jacobian grid file '" + path + "': " + problem), path_(path) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// Name and version written in (and required of) every file.
constexpr const char* kJacobianGridFormat = "vcl_jacobian_grid";
constexpr int kJacobianGridFormatVersion = 1;

/// Writes the grid as YAML text, e.g.
/// \code
/// # visual_collision_learning image-Jacobian grid (J in px/rad, dx = J dq)
/// format: vcl_jacobian_grid
/// version: 1
/// spec: {n1: 11, n2: 11, q_min: [0, 0.87266462599716477], q_max: [0.87266462599716477, 2.6179938779914944]}
/// cell_count: 121
/// cells:
///   - {i: 0, j: 0, valid: true, samples: 4, residual_rms_px: 0.5, condition: 2, online_updates: 0,
///      J: [-120.5, -80.25, 310, 95.125]}       (one line per cell, row-major, J as [J00, J01, J10, J11])
/// checksum_fnv1a64: 0123456789abcdef
/// \endcode
/// Doubles are printed with %.17g, so load() gives them back bit for bit; non-finite values are written as YAML's
/// .nan / .inf / -.inf. The checksum is the 64-bit FNV-1a of every byte before the "checksum_fnv1a64" line.
/// The text goes to "<path>.tmp.<pid>" in the same directory, is flushed and fsynced, then renamed over path, so
/// a crash leaves the old file or the new one, never half of one.
/// @throws std::runtime_error naming the file when it cannot be written (the temporary file is removed).
void saveJacobianGrid(const JacobianGrid& grid, const std::string& path);

/// Reads a file written by saveJacobianGrid(); opens it read-only and never modifies it.
/// @throws JacobianGridFileError when the file is missing or unreadable, is not this format, has another version,
/// is truncated (no checksum line, fewer cell lines than cell_count), has a cell_count other than n1 * n2, a spec
/// out of range, a malformed line, a non-finite value where one is not allowed (the J of a valid cell, the spec),
/// trailing bytes after the checksum, or a checksum mismatch (an edited value). Checks run in that order, so an
/// edit that breaks the structure is reported as what it broke, any other edit as a checksum mismatch.
JacobianGrid loadJacobianGrid(const std::string& path);

}  // namespace jacobian
}  // namespace visual_collision_learning
