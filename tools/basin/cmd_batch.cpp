// `basin batch MANIFEST --out-dir DIR`: the work of `basin decimate` (or `basin segment`) over a list of
// files, N at a time, resumable, with a summary DIR/batch.csv.
//
// Each file runs in its own forked worker process: a file that crashes or exhausts memory fails alone, and
// the worker's OpenMP passes get their share of the cores (no oversubscription with -j > 1). Outputs mirror
// the inputs' folders under DIR (NAME: the input's path relative to the manifest's folder). A file's output
// is complete once DIR/.basin-batch/NAME.done exists and matches: it is written after the output's rename and
// records what the output was made from (basin version, options, input path, size and mtime) and the output's
// own size and mtime, so a killed run resumes where it stopped and a changed input or option is redone.
#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif
#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cctype>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <thread>

#include "basin/error.hpp"
#include "cli.hpp"
#include "mesh_work.hpp"

#ifndef BASIN_VERSION
#define BASIN_VERSION "0.0.0"
#endif

namespace basin::cli {

namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const char* const kStateDir = ".basin-batch";
const char* const kCsvHeader = "input,output,faces_in,faces_out,error,time_s,status,message\n";

struct BatchArgs {
  std::string manifest, out_dir, command = "decimate", format;
  int jobs = 1;
  bool quiet = false, force = false;
  DecimateWork work;  ///< decimate's work flags; `--command segment` uses their seg, load and binary
  CLI::App* app = nullptr;
};

enum class Status { kPending, kOk, kFailed, kSkipped };

const char* to_string(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kFailed: return "failed";
    case Status::kSkipped: return "skipped";
    default: return "pending";
  }
}

struct Job {
  int line = 0;         ///< line in the manifest
  std::string input;    ///< as opened: relative entries joined to the manifest's folder
  std::string name;     ///< output path relative to DIR, '/'-separated (mirrored_name)
  std::string output;   ///< DIR/name
  std::string key;      ///< what the output is made from (done_key)
  Status status = Status::kPending;
  FileResult result;
  double seconds = 0;
  std::string message;
  size_t duplicate_of = SIZE_MAX;  ///< a second listing of a file: the job of its first
};

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

/// The manifest's entries (line, path as written): blank lines and lines starting with '#' skipped.
std::vector<std::pair<int, std::string>> read_manifest(const std::string& manifest, fs::path& base) {
  std::ifstream file;
  std::istream* in = &std::cin;
  base.clear();  // stdin: relative paths are relative to the working directory
  if (manifest != "-") {
    std::error_code ec;
    if (!fs::exists(manifest, ec)) throw IoError(IoError::Kind::kNotFound, manifest, "no such file");
    if (fs::is_directory(manifest, ec)) throw IoError(IoError::Kind::kUnreadable, manifest, "is a directory");
    file.open(manifest);
    if (!file) throw IoError(IoError::Kind::kUnreadable, manifest, "cannot be opened for reading");
    in = &file;
    base = fs::path(manifest).parent_path();
  }
  std::vector<std::pair<int, std::string>> entries;
  std::string line;
  for (int n = 1; std::getline(*in, line); ++n) {
    // A UTF-8 byte-order mark (a Windows editor's) is no part of the first name.
    if (n == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
    const std::string t = trim(line);
    if (!t.empty() && t[0] != '#') entries.emplace_back(n, t);
  }
  if (in->bad()) throw IoError(IoError::Kind::kUnreadable, manifest, "read error");
  return entries;
}

/// The folder relative entries are relative to: the manifest's, or for stdin the working directory; absolute
/// and lexically normal, without a trailing separator.
fs::path manifest_root(const fs::path& base) {
  fs::path root = (base.empty() ? fs::current_path() : fs::absolute(base)).lexically_normal();
  if (!root.has_filename() && root != root.root_path()) root = root.parent_path();
  return root;
}

/// `input`'s output path relative to DIR: its path relative to `root`, with the --format extension when one
/// is given. An input outside `root` (an absolute path elsewhere, or one through ..) keeps its whole absolute
/// path under DIR, as `rsync --relative` does. The name depends on the input's path alone, never on the other
/// entries: inputs of one file name in two folders get the two folders.
fs::path mirrored_name(const std::string& input, const fs::path& root, const std::string& format) {
  const fs::path path = fs::absolute(input).lexically_normal();
  fs::path name = path.lexically_relative(root);
  if (name.empty() || *name.begin() == "..") name = path.relative_path();
  if (!format.empty() && name.has_filename()) name.replace_extension("." + format);
  return name;
}

/// Names every job's output (DIR/Job::name). Two inputs that would write one file (with --format, `a.obj`
/// and `a.ply` of one folder) cannot both: the first in manifest order writes it, the later fails, so no
/// output is renamed by a line added to the manifest.
void assign_names(std::vector<Job>& jobs, const fs::path& base, const std::string& out_dir,
                  const std::string& format) {
  const fs::path root = manifest_root(base);
  std::map<std::string, const Job*> taken;
  for (Job& j : jobs) {
    if (j.status == Status::kFailed) continue;
    const fs::path name = mirrored_name(j.input, root, format);
    j.name = name.generic_string();
    if (!name.has_filename()) {
      j.status = Status::kFailed;
      j.message = j.input + ": names a folder, not a mesh file";
      continue;
    }
    const auto first = taken.emplace(j.name, &j);
    if (!first.second) {
      j.status = Status::kFailed;
      j.message = j.input + ": its output " + (fs::path(out_dir) / name).string() +
                  " is that of manifest line " + std::to_string(first.first->second->line) + " (" +
                  first.first->second->input + ") too; rename one of the two";
    }
  }
}

struct Stamp {
  bool exists = false;
  long long size = 0, mtime_ns = 0;
};

Stamp stamp(const std::string& path) {
  struct stat st{};
  Stamp s;
  if (::stat(path.c_str(), &st) != 0) return s;
  s.exists = true;
  s.size = static_cast<long long>(st.st_size);
  s.mtime_ns = static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
  return s;
}

std::string exact(double x) {
  std::ostringstream s;
  s << std::setprecision(17) << x;
  return s.str();
}

/// Every option that shapes an output, resolved (so `-r 0.1` and `--ratio 0.1` agree, and a changed library
/// default is seen), then the flags as given (CLI11's canonical spelling).
std::string options_key(const BatchArgs& a) {
  std::ostringstream k;
  k << "command " << a.command << "\nformat " << a.format << "\nbinary " << a.work.binary << "\n";
  const LoadOptions load = a.work.load.to_options();
  k << "weld " << load.weld << " " << exact(load.weld_tolerance) << "\n";
  // Every table field that changes the output, by its table name.
  auto fields = [&k](const char* what, const auto& table, const auto& options) {
    k << what;
    for (const auto& row : table) {
      if (!row.same_output_for_any) k << " " << row.name << " " << exact(row.get(options));
    }
    k << "\n";
  };
  if (a.command == "decimate") {
    fields("decimate", decimate_option_table(), a.work.to_options());
    if (a.work.segments()) {
      k << "crease_merge " << a.work.crease.enabled(a.work.seg.segment_mode());
      fields("", crease_merge_option_table(), a.work.crease.to_options());
    }
  }
  if (a.command == "segment" || a.work.segments()) {
    fields("segment", segment_option_table(), a.work.seg.to_options());
    k << "automatic " << (a.command == "segment" && a.work.seg.automatic_count()) << "\n";
  }
  // The flags given, minus those of the batch itself, the thread count (they do not change an output) and the
  // option tables' (keyed above as resolved: `-r 0.050` is `--ratio 0.05`, a bare --preserve-boundaries is
  // `preserve`; where a table is not keyed above, its options do not shape the output).
  std::set<std::string> batch_only = {"MANIFEST", "out-dir", "jobs", "quiet", "force"};
  for (const auto& row : decimate_option_table()) batch_only.insert(row.flag + 2);  // names without "--"
  for (const auto& row : segment_option_table()) batch_only.insert(row.flag + 2);
  for (const auto& row : crease_merge_option_table()) batch_only.insert(row.flag + 2);
  std::istringstream given(a.app->config_to_str(false, false));
  for (std::string line; std::getline(given, line);) {
    const std::string name = trim(line.substr(0, line.find('=')));
    if (!line.empty() && batch_only.count(name) == 0) k << "flag " << line << "\n";
  }
  return k.str();
}

/// What `job`'s output is made from; its .done record starts with this.
std::string done_key(const Job& j, const std::string& options) {
  std::error_code ec;
  const Stamp in = stamp(j.input);
  std::ostringstream k;
  k << "basin " << BASIN_VERSION << "\ninput " << fs::weakly_canonical(j.input, ec).string() << "\ninput_size "
    << in.size << "\ninput_mtime_ns " << in.mtime_ns << "\n"
    << options;
  return k.str();
}

std::string done_path(const BatchArgs& a, const Job& j) {
  return (fs::path(a.out_dir) / kStateDir / (j.name + ".done")).string();
}

std::string one_line(std::string s) {
  std::replace_if(s.begin(), s.end(), [](char c) { return c == '\n' || c == '\r' || c == '\t'; }, ' ');
  return s;
}

/// The record written after the output's rename: the key, then the output's stamp and the summary, then a
/// line per side file the input's load read (an OBJ's material library and textures, a glTF's buffers and
/// images): its stamp and path, so that a changed texture makes the output out of date too; then a line per
/// file the run wrote (every LOD level, the textures and library beside an OBJ output, ...), so that one
/// deleted or changed makes it out of date as well.
std::string done_record(const Job& j, const FileResult& r, const Stamp& out, const std::string& message,
                        const std::vector<std::string>& written) {
  std::ostringstream s;
  s << j.key << "--\n"
    << out.size << " " << out.mtime_ns << "\n"
    << r.faces_in << " " << r.faces_out << " " << r.regions << " " << exact(r.error) << "\n"
    << "message " << (message.empty() ? std::string("-") : one_line(message)) << "\n";
  std::error_code ec;
  for (const std::string& f : r.files_read) {
    const Stamp side = stamp(f);
    s << "read " << side.size << " " << side.mtime_ns << " " << fs::weakly_canonical(f, ec).string() << "\n";
  }
  for (const std::string& f : written) {
    const Stamp w = stamp(f);
    s << "wrote " << w.size << " " << w.mtime_ns << " " << fs::weakly_canonical(f, ec).string() << "\n";
  }
  return s.str();
}

/// Every file `j`'s run wrote: its output (with --lods every level's) and the side files each names.
std::vector<std::string> files_written(const BatchArgs& a, const Job& j) {
  std::vector<std::string> outputs;
  if (a.command != "segment" && !a.work.lods.empty()) {
    for (size_t i = 0; i < a.work.lod_ratios().size(); ++i) outputs.push_back(lod_path(j.output, i));
  } else {
    outputs.push_back(j.output);
  }
  std::vector<std::string> all;
  for (const std::string& o : outputs) {
    all.push_back(o);
    for (std::string& f : files_beside(o)) all.push_back(std::move(f));
  }
  return all;
}

/// The file that stands for `j`'s output: the output itself, or with --lods its deepest level (written last).
std::string written_file(const BatchArgs& a, const Job& j) {
  if (a.command != "segment" && !a.work.lods.empty()) return lod_path(j.output, a.work.lod_ratios().size() - 1);
  return j.output;
}

/// True when `j`'s output is complete and up to date: its record matches the key and the output is the file
/// the record describes. Fills in the summary from the record.
bool up_to_date(const BatchArgs& a, Job& j) {
  std::ifstream in(done_path(a, j), std::ios::binary);
  if (!in) return false;
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  if (s.compare(0, j.key.size(), j.key) != 0 || s.compare(j.key.size(), 3, "--\n") != 0) return false;
  std::istringstream rest(s.substr(j.key.size() + 3));
  Stamp recorded;
  std::string error;
  FileResult r;
  if (!(rest >> recorded.size >> recorded.mtime_ns >> r.faces_in >> r.faces_out >> r.regions >> error)) return false;
  std::string word, message;
  if (!(rest >> word) || word != "message") return false;
  std::getline(rest >> std::ws, message);
  const Stamp out = stamp(written_file(a, j));
  if (!out.exists || out.size != recorded.size || out.mtime_ns != recorded.mtime_ns) return false;
  while (rest >> word) {
    Stamp side;
    std::string path;
    if (word != "read" && word != "wrote") return false;
    if (!(rest >> side.size >> side.mtime_ns) || !std::getline(rest >> std::ws, path)) return false;
    const Stamp now = stamp(path);
    if (!now.exists || now.size != side.size || now.mtime_ns != side.mtime_ns) return false;
  }
  r.error = std::strtod(error.c_str(), nullptr);
  j.result = r;
  j.message = "up to date; " + message;  // the run's own message: its stop and warnings
  return true;
}

/// Removes temporaries a killed writer left for this batch's outputs: save_mesh writes
/// ".<stem>.tmp<8 hex digits><ext>" beside the target. Also the state folder's own temporaries.
void remove_stale_temporaries(const BatchArgs& a, const std::vector<Job>& jobs) {
  std::map<fs::path, std::set<std::string>> names;  // output folder -> the file names the batch writes in it
  for (const Job& j : jobs) {
    if (j.name.empty()) continue;
    const fs::path output = fs::path(a.out_dir) / j.name;
    names[output.parent_path()].insert(output.filename().string());
  }
  std::error_code ec;
  for (const auto& [folder, files] : names) {
    for (const auto& e : fs::directory_iterator(folder, ec)) {
      const std::string f = e.path().filename().string();
      const std::string ext = e.path().extension().string();
      if (f.size() < 1 + 12 + ext.size() || f[0] != '.') continue;
      const std::string rest = f.substr(0, f.size() - ext.size());
      const std::string tag = rest.substr(rest.size() - 12);
      const bool hex = std::all_of(tag.begin() + 4, tag.end(), [](char c) { return std::isxdigit(c) != 0; });
      if (tag.compare(0, 4, ".tmp") != 0 || !hex) continue;
      if (files.count(rest.substr(1, rest.size() - 13) + ext)) fs::remove(e.path(), ec);
    }
  }
  for (const auto& e : fs::recursive_directory_iterator(fs::path(a.out_dir) / kStateDir, ec)) {
    const std::string f = e.path().filename().string();
    if (f[0] == '.' && f.find(".tmp") != std::string::npos && e.is_regular_file(ec)) fs::remove(e.path(), ec);
  }
}

/// Runs one file (in a worker process) and returns its result as one tab-separated line.
std::string work_one(const BatchArgs& a, const Job& j) {
  std::string status = "failed", message;
  FileResult r;
  try {
    std::error_code ec;
    fs::remove(done_path(a, j), ec);  // from here until the new record, the output is not up to date
    // The input's folders, mirrored under DIR and under its state folder.
    ensure_dir(fs::path(j.output).parent_path().string());
    ensure_dir(fs::path(done_path(a, j)).parent_path().string());
    if (a.command == "segment") {
      SegmentWork w;
      w.seg = a.work.seg;
      w.load = a.work.load;
      w.binary = a.work.binary;
      r = w.run(j.input, j.output);
      message = std::to_string(r.regions) + " regions";
    } else {
      r = a.work.run(j.input, j.output);
      message = "stop: " + r.stop;
      if (!a.work.lods.empty()) message += ", " + std::to_string(a.work.lod_ratios().size()) + " LODs";
      if (r.regions > 0) message += ", " + std::to_string(r.regions) + " regions";
    }
    // What a single `basin decimate` warns of (run_warnings among them), here where a batch's user reads it.
    for (const std::string& w : r.warnings) message += "; warning: " + w;
    write_file_atomic(done_path(a, j), done_record(j, r, stamp(written_file(a, j)), message, files_written(a, j)));
    status = "ok";
  } catch (const std::bad_alloc&) {
    message = j.input + ": out of memory";
  } catch (const std::exception& e) {
    message = e.what();
  }
  std::ostringstream s;
  s << status << "\t" << r.faces_in << "\t" << r.faces_out << "\t" << r.regions << "\t" << exact(r.error) << "\t"
    << one_line(message) << "\n";
  return s.str();
}

void parse_result(Job& j, const std::string& line, int wait_status) {
  std::istringstream in(line);
  std::string status, error;
  FileResult r;
  if (in >> status >> r.faces_in >> r.faces_out >> r.regions >> error && (status == "ok" || status == "failed")) {
    in.get();
    std::getline(in, j.message);
    r.error = std::strtod(error.c_str(), nullptr);
    j.result = r;
    j.status = status == "ok" ? Status::kOk : Status::kFailed;
    return;
  }
  j.status = Status::kFailed;
  if (WIFSIGNALED(wait_status)) {
    const int sig = WTERMSIG(wait_status);
    j.message = j.input + ": worker killed by signal " + std::to_string(sig) + " (" + strsignal(sig) + ")";
  } else {
    j.message = j.input + ": worker exited with status " +
                std::to_string(WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : -1) + " and no result";
  }
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos && trim(s) == s) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string csv_row(const BatchArgs& a, const Job& j) {
  std::ostringstream s;
  const bool counted = j.status != Status::kFailed;
  s << csv_field(j.input) << "," << csv_field(written_file(a, j)) << ",";
  if (counted) s << j.result.faces_in << "," << j.result.faces_out;
  else s << ",";
  s << ",";
  if (counted && std::isfinite(j.result.error)) s << std::setprecision(6) << j.result.error;
  s << "," << std::fixed << std::setprecision(3) << j.seconds << "," << to_string(j.status) << ","
    << csv_field(j.message) << "\n";
  return s.str();
}

/// One line per file on stderr.
void progress(const BatchArgs& a, const Job& j, size_t done, size_t total) {
  if (a.quiet && j.status != Status::kFailed) return;
  std::ostringstream s;
  s << "basin batch: [" << done << "/" << total << "] " << j.input << ": " << to_string(j.status);
  if (j.status == Status::kFailed) {
    s << ": " << j.message;
  } else {
    s << ", " << j.result.faces_in << " -> " << j.result.faces_out << " faces";
    if (j.status == Status::kOk) s << ", " << std::fixed << std::setprecision(2) << j.seconds << " s";
    s << " -> " << written_file(a, j);
  }
  std::cerr << s.str() << "\n";
}

/// Holds DIR/.basin-batch/lock for the process's life: one batch per output folder at a time.
void lock_out_dir(const BatchArgs& a) {
  const std::string path = (fs::path(a.out_dir) / kStateDir / "lock").string();
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT, 0644);
  if (fd < 0) throw IoError(IoError::Kind::kWrite, path, std::string("cannot be created (") + strerror(errno) + ")");
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    throw IoError(IoError::Kind::kWrite, a.out_dir, "another basin batch is writing to this folder (" + path + ")");
  }
  // The descriptor stays open (and the lock held) until exit; workers inherit it and die with the batch.
}

struct Worker {
  pid_t pid = -1;
  int fd = -1;
  size_t job = 0;
  std::string out;
  Clock::time_point start;
};

/// Forks a worker for `job`: it runs the file, writes its result line to a pipe and exits.
Worker start_worker(const BatchArgs& a, std::vector<Job>& jobs, size_t job, int jobs_in_parallel) {
  int fds[2];
  Worker w;
  w.job = job;
  w.start = Clock::now();
  std::cout.flush();
  std::cerr.flush();
  if (::pipe(fds) != 0) throw IoError(IoError::Kind::kWrite, a.out_dir, std::string("pipe: ") + strerror(errno));
  const pid_t parent = ::getpid();
  w.pid = ::fork();
  if (w.pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw IoError(IoError::Kind::kWrite, a.out_dir, std::string("cannot start a worker (fork: ") + strerror(errno) + ")");
  }
  if (w.pid == 0) {
#ifdef __linux__
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // a killed batch takes its workers with it
#endif
    if (::getppid() != parent) ::_exit(3);
    ::close(fds[0]);
#ifdef _OPENMP
    // Each worker gets its share of the cores for the library's OpenMP passes.
    if (jobs_in_parallel > 1) omp_set_num_threads(std::max(1, omp_get_max_threads() / jobs_in_parallel));
#else
    (void)jobs_in_parallel;
#endif
    const std::string line = work_one(a, jobs[job]);
    size_t off = 0;
    while (off < line.size()) {
      const ssize_t n = ::write(fds[1], line.data() + off, line.size() - off);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) ::_exit(4);
      off += static_cast<size_t>(n);
    }
    ::_exit(0);  // no destructors or atexit handlers of the parent's state
  }
  ::close(fds[1]);
  w.fd = fds[0];
  return w;
}

/// The error of a job whose output (with --lods, any level's) is the input of a manifest entry (`inputs`:
/// canonical path -> manifest line); empty when it is none.
std::string input_written_by(const BatchArgs& a, const Job& j, const std::map<std::string, int>& inputs) {
  std::vector<std::string> written;
  const size_t levels = a.command == "segment" ? 0 : a.work.lod_ratios().size();
  if (levels == 0) written.push_back(j.output);
  for (size_t i = 0; i < levels; ++i) written.push_back(lod_path(j.output, i));
  for (const std::string& w : written) {
    std::error_code ec;
    const std::string canonical = fs::weakly_canonical(w, ec).string();
    const auto it = inputs.find(ec ? w : canonical);
    if (it != inputs.end()) {
      return w + ": refusing to overwrite the input of manifest line " + std::to_string(it->second) +
             "; choose another --out-dir";
    }
  }
  return "";
}

int run_batch(BatchArgs& a) {
  const auto t0 = Clock::now();
  if (a.command != "decimate" && a.command != "segment") throw OptionError("--command must be decimate or segment");
  if (a.command == "segment") {
    std::vector<std::string> decimate_only = {"--keep-smooth-boundaries", "--lods", "--labels-from"};
    for (const auto& row : decimate_option_table()) decimate_only.push_back(row.flag);
    for (const auto& row : crease_merge_option_table()) decimate_only.push_back(row.flag);
    for (const std::string& f : decimate_only) {
      if (a.app->count(f) > 0) throw UsageError(f + " applies to --command decimate only");
    }
  }
  if (a.jobs == 0) a.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (!a.format.empty() && a.format[0] == '.') a.format.erase(0, 1);
  if (!a.format.empty()) {
    refuse_unwritable_format_name("--format", a.format);
  }
  if (a.command == "decimate") a.work.refuse_unused_segmentation(a.work.why_unsegmented());
  const std::string options = options_key(a);  // checks every flag before any file is touched

  fs::path base;
  const auto entries = read_manifest(a.manifest, base);
  std::vector<Job> jobs;
  std::map<std::string, int> first_line;
  for (const auto& [line, path] : entries) {
    Job j;
    j.line = line;
    j.input = (fs::path(path).is_absolute() || base.empty() ? fs::path(path) : base / path).lexically_normal().string();
    std::error_code ec;
    const std::string canonical = fs::weakly_canonical(j.input, ec).string();
    const auto seen = first_line.emplace(ec ? j.input : canonical, line);
    if (!seen.second) {
      j.status = Status::kFailed;
      j.message = j.input + ": listed twice in the manifest (first on line " + std::to_string(seen.first->second) + ")";
      for (size_t k = 0; k < jobs.size(); ++k) {
        if (jobs[k].line == seen.first->second) j.duplicate_of = k;
      }
    }
    jobs.push_back(std::move(j));
  }
  assign_names(jobs, base, a.out_dir, a.format);
  // Every row names the file its entry writes (batch.csv's output column: for a failed file, the one it was
  // to write); a second listing's, the file its first listing writes.
  for (Job& j : jobs) {
    const std::string& name = j.duplicate_of < jobs.size() ? jobs[j.duplicate_of].name : j.name;
    if (!name.empty()) j.output = (fs::path(a.out_dir) / name).string();
  }
  ensure_dir(a.out_dir);
  ensure_dir((fs::path(a.out_dir) / kStateDir).string());
  lock_out_dir(a);
  remove_stale_temporaries(a, jobs);

  const std::string csv_path = (fs::path(a.out_dir) / "batch.csv").string();
  write_file_atomic(csv_path, kCsvHeader);
  std::FILE* csv = std::fopen(csv_path.c_str(), "a");
  if (!csv) throw IoError(IoError::Kind::kWrite, csv_path, "cannot be opened for appending");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> csv_guard(csv, std::fclose);
  size_t finished = 0;
  auto record = [&](const Job& j) {
    const std::string row = csv_row(a, j);
    if (std::fputs(row.c_str(), csv) < 0 || std::fflush(csv) != 0) {
      throw IoError(IoError::Kind::kWrite, csv_path, "cannot be written (disk full?)");
    }
    progress(a, j, ++finished, jobs.size());
  };

  std::vector<size_t> todo;
  for (size_t i = 0; i < jobs.size(); ++i) {
    Job& j = jobs[i];
    if (j.status == Status::kFailed) {
      record(j);
      continue;
    }
    // An output that is another entry's input would destroy it (and change what that entry reads with the
    // job count): that entry's file is refused before any work, as `basin decimate` refuses its own input.
    if (const std::string clash = input_written_by(a, j, first_line); !clash.empty()) {
      j.status = Status::kFailed;
      j.message = clash;
      record(j);
      continue;
    }
    j.key = done_key(j, options);
    if (!a.force && up_to_date(a, j)) {
      j.status = Status::kSkipped;
      record(j);
    } else {
      todo.push_back(i);
    }
  }
  if (jobs.empty()) std::cerr << "basin batch: " << a.manifest << ": warning: no inputs\n";

  const int parallel = static_cast<int>(std::min<size_t>(static_cast<size_t>(a.jobs), std::max<size_t>(1, todo.size())));
  std::vector<Worker> running;
  size_t next = 0;
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && running.size() < static_cast<size_t>(parallel)) {
      running.push_back(start_worker(a, jobs, todo[next++], parallel));
    }
    std::vector<pollfd> fds;
    for (const Worker& w : running) fds.push_back({w.fd, POLLIN, 0});
    if (::poll(fds.data(), fds.size(), -1) < 0 && errno != EINTR) {
      throw IoError(IoError::Kind::kUnreadable, a.out_dir, std::string("poll: ") + strerror(errno));
    }
    for (size_t k = fds.size(); k-- > 0;) {
      if (fds[k].revents == 0) continue;
      Worker& w = running[k];
      char buf[4096];
      const ssize_t n = ::read(w.fd, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n > 0) {
        w.out.append(buf, static_cast<size_t>(n));
        continue;
      }
      // End of the pipe: the worker is done (or dead).
      ::close(w.fd);
      int status = 0;
      while (::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
      }
      Job& j = jobs[w.job];
      j.seconds = std::chrono::duration<double>(Clock::now() - w.start).count();
      parse_result(j, w.out, status);
      record(j);
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
    }
  }

  // The final summary in manifest order (rows were appended in the order files finished).
  std::string text = kCsvHeader;
  size_t ok = 0, skipped = 0, failed = 0;
  for (const Job& j : jobs) {
    text += csv_row(a, j);
    ok += j.status == Status::kOk;
    skipped += j.status == Status::kSkipped;
    failed += j.status == Status::kFailed;
  }
  csv_guard.reset();
  write_file_atomic(csv_path, text);
  if (!a.quiet) {
    std::cerr << "basin batch: " << ok << " ok, " << skipped << " skipped, " << failed << " failed in " << std::fixed
              << std::setprecision(1) << std::chrono::duration<double>(Clock::now() - t0).count()
              << " s; summary in " << csv_path << "\n";
  }
  return failed > 0 ? kExitBadInput : kExitOk;
}

void add_batch_command(CLI::App& app, std::function<int()>* run) {
  auto args = std::make_shared<BatchArgs>();
  CLI::App* sub = app.add_subcommand(
      "batch", "Run decimate (or segment) over a manifest of files, in parallel, resumable, with a batch.csv");
  args->app = sub;
  sub->add_option("MANIFEST", args->manifest,
                  "Text file of input paths, one per line (blank lines and # comments skipped; relative paths are "
                  "relative to its folder), or - for stdin (relative to the working directory)")
      ->required();
  sub->add_option(
         "--out-dir,-o", args->out_dir,
         "Folder of the outputs (each at its input's path relative to the manifest's folder), batch.csv "
         "and .basin-batch/")
      ->required();
  sub->add_option("--jobs,-j", args->jobs, "Files in parallel (worker processes); 0: one per core")
      ->capture_default_str()
      ->check(in_range(OptionType::kInteger, OptionRange::closed(0, 1024)));
  sub->add_option("--command", args->command, "Work per file: decimate or segment, with that command's flags")
      ->capture_default_str();
  sub->add_option("--format", args->format,
                  "Output format (obj, off, ply, stl, gltf, glb); default: the input's extension");
  sub->add_flag("--force", args->force, "Redo every file, even those up to date");
  sub->add_flag("--quiet,-q", args->quiet, "No progress lines (failures still print)");
  args->work.add_to(*sub);
  sub->callback([run, args] {
    args->work.finish_parse();
    *run = [args] { return run_batch(*args); };
  });
}

const CommandRegistrar kRegisterBatch(30, add_batch_command);
}  // namespace

}  // namespace basin::cli
