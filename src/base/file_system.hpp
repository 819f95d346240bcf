// The files and folders tubeswarm writes: never through a link it did not create, never over a device, a
// FIFO or a folder, and every temporary created anew (O_EXCL | O_NOFOLLOW), whatever stood at its name.
#pragma once

#include <cstdio>
#include <string>

namespace tubeswarm {

// What stands at `path`, the path itself and never what a link points to.
enum class Entry { None, File, Folder, Link, Other };
Entry entry_at(const std::string& path);
// "a symbolic link", "a device, FIFO or socket", ... for messages.
std::string entry_words(Entry entry);

// Throws std::runtime_error ("WHAT PATH is a symbolic link ...") unless `path` is nothing yet or a regular
// file, so that a file written there replaces only a file. `what` names it: "the PNG file".
void check_file_target(const std::string& path, const std::string& what);
// The same for a folder tubeswarm writes into or deletes in: nothing yet, or a real folder (not a link).
void check_folder_target(const std::string& path, const std::string& what);

// Creates `path` for writing as a new file: an entry left at that name (a temporary of a process that
// died) is unlinked first, a link without following it. Returns -1 and sets errno on failure.
int create_new_file(const std::string& path);
// The same as a stdio stream ("wb"), nullptr on failure.
FILE* create_new_stream(const std::string& path);

// Writes `content` to a temporary file beside `path`, then renames it into place (a reader never sees half
// a file). Throws std::runtime_error naming the path on failure, leaving nothing behind.
void write_atomically(const std::string& path, const std::string& content);

}  // namespace tubeswarm
