#pragma once
// Publishing a finished file under its final name in one step (rename), with or without
// replacing what is there. Without replacement the check and the rename are one atomic
// operation (renameat2 RENAME_NOREPLACE, or link + unlink where the file system lacks it), so
// that a second run that finished meanwhile is never overwritten silently.

#include <filesystem>

namespace gpcddp::io {

/// Renames `from` to `to`. replace false: fails (returns false, `from` left in place) if `to`
/// exists, also if it appeared an instant before. Throws std::filesystem::filesystem_error on
/// any other failure.
bool publishFile(const std::filesystem::path& from, const std::filesystem::path& to, bool replace);

}  // namespace gpcddp::io
