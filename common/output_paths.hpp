#pragma once

/// @file
/// Checks of the output paths a user gives, run before any work so that a long run does not
/// end on a path it could never write, and errors that name the user's path, not a hidden
/// temporary one.

#include <string>
#include <vector>

namespace pccbf {

/// Checks that the file `path` can be written: it is not a folder, and its folder exists, is a
/// folder and is writable. `option` names the argument in messages ("--out").
/// @throws pccbf::Error (kConfig) "--out PATH: is a folder; give the path of the file to write",
///   "--out PATH: the folder DIR does not exist; create it first", "... DIR is not a folder",
///   "--out PATH: cannot write in DIR (Permission denied)".
void CheckOutputFile(const std::string& option, const std::string& path);

/// What PrepareOutputFolder does with the outputs of an earlier run that it finds in the folder.
enum class EarlierRun {
  kRefuse,   ///< Throw, naming them: one run never silently replaces another's results.
  kReplace,  ///< Remove them (the user passed --force, or the folder is the caller's own).
};

/// Makes the folder `dir` ready for a run's outputs: creates it and its parents when missing,
/// removes the hidden temporaries ".NAME.partial*" of a run that was killed, and deals with
/// each entry of `outputs` (files or folders, relative to `dir`) that an earlier run left as
/// `earlier_run` says. Other files are left alone.
/// @throws pccbf::Error (kConfig) "--out DIR: is a file, not a folder",
///   "--out DIR: cannot create the folder (...)" or, with kRefuse,
///   "--out DIR: holds the outputs of an earlier run (report.json, ticks.csv); pass --force to
///   replace them, or choose another folder"; (kOutput) when an old output cannot be removed.
void PrepareOutputFolder(const std::string& option, const std::string& dir, const std::vector<std::string>& outputs,
                         EarlierRun earlier_run);

}  // namespace pccbf
