#pragma once
/// @file
/// Atomic file output: contents go to a temporary file in the destination folder, are flushed
/// to disk, and replace the destination with one rename. A reader (or a run killed at any
/// moment) sees either the old file or the complete new one, never a partial file.

#include <filesystem>
#include <string_view>

namespace sinew {

/// Writes `contents` to `path` atomically. Creates missing parent folders.
/// Throws Error naming the path when the folder is unwritable or the disk is full.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace sinew
