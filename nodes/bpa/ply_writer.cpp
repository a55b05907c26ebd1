#include "ply_writer.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace dfg::bpa {

std::string write_ply(const std::string& path, const std::vector<msg::Point3f>& vertices,
                      const std::vector<std::int32_t>& triangles) {
  static_assert(sizeof(msg::Point3f) == 12, "Point3f is three packed floats");
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return "cannot write '" + path + "': " + std::strerror(errno);
  const std::size_t faces = triangles.size() / 3;
  std::fprintf(f,
               "ply\nformat binary_little_endian 1.0\ncomment dfg bpa node\n"
               "element vertex %zu\nproperty float x\nproperty float y\nproperty float z\n",
               vertices.size());
  if (faces > 0)
    std::fprintf(f, "element face %zu\nproperty list uchar int vertex_indices\n", faces);
  std::fprintf(f, "end_header\n");
  bool ok =
      std::fwrite(vertices.data(), sizeof(msg::Point3f), vertices.size(), f) == vertices.size();
  const unsigned char three = 3;
  for (std::size_t t = 0; ok && t < faces; ++t)
    ok = std::fwrite(&three, 1, 1, f) == 1 &&
         std::fwrite(&triangles[3 * t], sizeof(std::int32_t), 3, f) == 3;
  ok = (std::fclose(f) == 0) && ok;
  return ok ? std::string() : "write error on '" + path + "'";
}

}  // namespace dfg::bpa
