#include "dfg_datasets/recording.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace dfg::datasets {

std::optional<Rigid> Trajectory::at(Nanos t) const {
  if (poses.empty() || t < poses.front().stamp || t > poses.back().stamp) return std::nullopt;
  auto it = std::lower_bound(poses.begin(), poses.end(), t,
                             [](const StampedPose& p, Nanos v) { return p.stamp < v; });
  if (it->stamp == t) return Rigid{to_matrix(it->q), it->p};
  const StampedPose& b = *it;
  const StampedPose& a = *(it - 1);
  double s = static_cast<double>(t - a.stamp) / static_cast<double>(b.stamp - a.stamp);
  return Rigid{to_matrix(slerp(a.q, b.q, s)), a.p + (b.p - a.p) * s};
}

std::vector<std::string> split_fields(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cur;
  auto flush = [&] {
    std::size_t b = cur.find_first_not_of(" \t\r\n"), e = cur.find_last_not_of(" \t\r\n");
    out.push_back(b == std::string::npos ? "" : cur.substr(b, e - b + 1));
    cur.clear();
  };
  if (sep == ' ') {  // any run of whitespace separates
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      std::size_t j = i;
      while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
      if (j > i) out.push_back(line.substr(i, j - i));
      i = j;
    }
    return out;
  }
  for (char c : line) {
    if (c == sep)
      flush();
    else
      cur += c;
  }
  flush();
  return out;
}

std::optional<Nanos> parse_seconds(const std::string& s) {
  if (s.empty()) return std::nullopt;
  std::size_t dot = s.find('.');
  std::string ip = s.substr(0, dot), fp = dot == std::string::npos ? "" : s.substr(dot + 1);
  if (ip.empty() || ip.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  if (fp.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  if (fp.size() > 9) fp = fp.substr(0, 9);
  while (fp.size() < 9) fp += '0';
  return static_cast<Nanos>(std::stoll(ip)) * kNanosPerSecond + static_cast<Nanos>(std::stoll(fp));
}

namespace {
double num(const std::string& f, const std::string& path, int line) {
  try {
    std::size_t used = 0;
    double v = std::stod(f, &used);
    if (used != f.size() || !std::isfinite(v)) throw std::invalid_argument(f);
    return v;
  } catch (const std::exception&) {
    throw std::runtime_error(path + ":" + std::to_string(line) + ": '" + f + "' is not a number");
  }
}
}  // namespace

Trajectory read_euroc_groundtruth(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read the ground-truth file");
  Trajectory tr;
  std::string line;
  int ln = 0;
  while (std::getline(in, line)) {
    ++ln;
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos)
      continue;
    auto f = split_fields(line, ',');
    if (f.size() < 8)
      throw std::runtime_error(path + ":" + std::to_string(ln) +
                               ": expected at least 8 columns (t, p xyz, q wxyz)");
    StampedPose p;
    try {
      p.stamp = std::stoll(f[0]);
    } catch (const std::exception&) {
      throw std::runtime_error(path + ":" + std::to_string(ln) + ": bad timestamp '" + f[0] + "'");
    }
    p.p = {num(f[1], path, ln), num(f[2], path, ln), num(f[3], path, ln)};
    p.q = {num(f[4], path, ln), num(f[5], path, ln), num(f[6], path, ln), num(f[7], path, ln)};
    if (!tr.poses.empty() && p.stamp <= tr.poses.back().stamp) {  // out of order: skipped
      ++tr.skipped;
      continue;
    }
    tr.poses.push_back(p);
  }
  return tr;
}

Trajectory read_tum_trajectory(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read the trajectory file");
  Trajectory tr;
  std::string line;
  int ln = 0;
  while (std::getline(in, line)) {
    ++ln;
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos)
      continue;
    auto f = split_fields(line, ' ');
    if (f.size() < 8)
      throw std::runtime_error(path + ":" + std::to_string(ln) +
                               ": expected 8 columns (t tx ty tz qx qy qz qw)");
    auto t = parse_seconds(f[0]);
    if (!t)
      throw std::runtime_error(path + ":" + std::to_string(ln) + ": bad timestamp '" + f[0] + "'");
    StampedPose p;
    p.stamp = *t;
    p.p = {num(f[1], path, ln), num(f[2], path, ln), num(f[3], path, ln)};
    p.q = {num(f[7], path, ln), num(f[4], path, ln), num(f[5], path, ln), num(f[6], path, ln)};
    if (!tr.poses.empty() && p.stamp <= tr.poses.back().stamp) {
      ++tr.skipped;
      continue;
    }
    tr.poses.push_back(p);
  }
  return tr;
}

}  // namespace dfg::datasets
