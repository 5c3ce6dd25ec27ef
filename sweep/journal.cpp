#include "sweep/journal.h"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "sweep/spec.h"

namespace vpsim::sweep {
namespace {

constexpr const char* kSpecFile = "/sweep-spec.txt";

// Creates the folder and any missing parents (mkdir -p).
Status MakeDir(const std::string& path) {
  std::error_code error;
  std::filesystem::create_directories(path, error);
  if (error)
    return Status::Error("cannot create folder " + path + ": " +
                         error.message());
  if (!std::filesystem::is_directory(path, error)) {
    return Status::Error(path + ": exists and is not a folder");
  }
  return Status::Ok();
}

Status Remove(const std::string& path) {
  if (std::remove(path.c_str()) == 0 || errno == ENOENT) return Status::Ok();
  return Status::Error("cannot delete " + path + ": " + std::strerror(errno));
}

// Deletes the journal's own files: *.point and their temporaries.
Status ClearPoints(const std::string& points_dir) {
  DIR* d = opendir(points_dir.c_str());
  if (d == nullptr)
    return errno == ENOENT ? Status::Ok()
                           : Status::Error("cannot list " + points_dir + ": " +
                                           std::strerror(errno));
  Status result;
  while (const dirent* e = readdir(d)) {
    const std::string name = e->d_name;
    if (name.ends_with(".point") ||
        name.find(".point.tmp.") != std::string::npos) {
      if (Status s = Remove(points_dir + "/" + name); !s.ok() && result.ok())
        result = s;
    }
  }
  closedir(d);
  return result;
}

}  // namespace

std::string PointJournalPath(const std::string& dir, int index) {
  char name[32];
  std::snprintf(name, sizeof name, "/points/%06d.point", index);
  return dir + name;
}

Status WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string temp = path + ".tmp." + std::to_string(getpid());
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) {
      std::remove(temp.c_str());
      return Status::Error("cannot write " + temp + ": " +
                           std::strerror(errno));
    }
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(temp.c_str());
    return Status::Error("cannot rename " + temp + " to " + path + ": " +
                         reason);
  }
  return Status::Ok();
}

Status ReadFileIfExists(const std::string& path, std::string* text,
                        bool* exists) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *exists = false;
    if (errno == ENOENT) return Status::Ok();
    return Status::Error("cannot read " + path + ": " + std::strerror(errno));
  }
  *exists = true;
  text->assign(std::istreambuf_iterator<char>(in), {});
  return Status::Ok();
}

Status PrepareJournal(const std::string& dir, const std::string& canonical_text,
                      bool restart) {
  if (Status s = MakeDir(dir); !s.ok()) return s;
  const std::string points = dir + "/points";
  const std::string spec_file = dir + kSpecFile;
  const std::string hash = CanonicalHash(canonical_text);
  if (restart) {
    for (const char* f :
         {"/results.csv", "/results.json", "/timings.csv", kSpecFile}) {
      if (Status s = Remove(dir + f); !s.ok()) return s;
    }
    if (Status s = ClearPoints(points); !s.ok()) return s;
  }
  if (Status s = MakeDir(points); !s.ok()) return s;
  std::string text;
  bool exists = false;
  if (Status s = ReadFileIfExists(spec_file, &text, &exists); !s.ok()) return s;
  const std::string mine = "hash " + hash + "\n" + canonical_text;
  if (!exists) return WriteFileAtomically(spec_file, mine);
  if (text == mine) return Status::Ok();
  const size_t newline = text.find('\n');
  const std::string was =
      newline == std::string::npos ? "" : text.substr(newline + 1);
  std::string what = DescribeDifference(was, canonical_text);
  if (what.empty()) what = "the journal's spec file does not parse";
  return Status::Error(
      dir + " holds a sweep of another spec (" + what +
      "): give another --out, or --restart to delete its results and "
      "run this spec");
}

}  // namespace vpsim::sweep
