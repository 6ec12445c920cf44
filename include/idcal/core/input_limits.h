// The limits idcal enforces on what it reads (README "Input limits"). Each exceeded limit is an
// InputError naming the file (and line or key) and the limit.
#ifndef IDCAL_CORE_INPUT_LIMITS_H_
#define IDCAL_CORE_INPUT_LIMITS_H_

#include <cstddef>
#include <istream>
#include <string>

namespace idcal {

// A structured text file read whole: experiment config, robot file, data dialect, URDF, bundle.json.
constexpr std::size_t kMaxTextFileBytes = 16u << 20;  // 16 MiB
// A file a bundle verifies by its digest (its training poses may be a large table).
constexpr std::size_t kMaxBundleFileBytes = 1u << 30;  // 1 GiB
// One line of a table (pose CSV, dialect table, joint or target CSV).
constexpr std::size_t kMaxTableLineBytes = 1u << 20;  // 1 MiB
// Columns of a table.
constexpr std::size_t kMaxTableColumns = 4096;
// The largest magnitude [mm] a measured coordinate or a Cartesian target may have (1 km): anything
// beyond is a unit, an overflow or a typing error, never a pose.
constexpr double kMaxCoordinateMm = 1e6;

// The whole file at `path`, refused (InputError naming it) when it is a directory, cannot be
// read, or is larger than max_bytes. `what` names the kind of file in messages ("YAML file").
std::string ReadTextFile(const std::string& path, std::size_t max_bytes, const std::string& what);

// InputError(source, line) when a table line or its field count exceeds the limits above.
void CheckTableLine(const std::string& source, int line, std::size_t bytes, std::size_t fields);

// Reads the next line of a table (up to '\n', which is dropped) into *line; false at the end of
// the input. The line limit is enforced while reading: a longer line is an InputError(source,
// line_number) once kMaxTableLineBytes bytes have been read, whatever its length.
bool ReadTableLine(std::istream& in, const std::string& source, int line_number, std::string* line);

}  // namespace idcal

#endif  // IDCAL_CORE_INPUT_LIMITS_H_
