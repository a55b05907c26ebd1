#include "dfg_sim/texture_cache.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace dfg::sim {

TextureCache::TextureCache(std::shared_ptr<const Scene> scene, std::size_t capacity)
    : scene_(std::move(scene)), capacity_(capacity), entries_(scene_->textures.size()) {}

const Texture* TextureCache::get(int index, std::uint64_t frame, float min_footprint) {
  if (index < 0 || static_cast<std::size_t>(index) >= entries_.size())
    throw std::out_of_range("texture index " + std::to_string(index) + " of " +
                            std::to_string(entries_.size()));
  const auto i = static_cast<std::size_t>(index);
  if (const auto& own = scene_->textures[i]) return own.get();
  Entry& e = entries_[i];
  if (i >= scene_->texture_specs.size()) return nullptr;  // a scene loaded with kSkip: untextured
  if (!e.texture || e.texture->first_level() > e.texture->level_for(min_footprint)) {
    std::string warning;  // photos are read at load time; the procedural kinds give none
    auto t = make_texture(scene_->texture_specs[i], warning);
    if (!e.texture) ++kept_;
    // a shape farther away may hold the old one for this frame (the same texture on two shapes)
    if (e.texture) retired_.push_back(std::move(e.texture));
    // make_texture's result is this cache's alone: it may drop its levels
    e.texture = std::const_pointer_cast<Texture>(t);
    ++built_;
  }
  const int level = e.texture->level_for(min_footprint);
  e.need = e.last_frame == frame ? std::min(e.need, level) : level;
  e.last_frame = frame;
  // at once, not at the frame's end: a first frame that sees a hundred posts far ahead would
  // otherwise hold them all at full resolution for a moment (the process's peak); never below
  // the finest level another shape of this frame asked for
  if (e.texture->first_level() < e.need - 2) e.texture->drop_levels_below(e.need - 2);
  return e.texture.get();
}

void TextureCache::trim(std::uint64_t frame) {
  retired_.clear();
  while (capacity_ > 0 && kept_ > capacity_) {
    Entry* oldest = nullptr;
    for (auto& e : entries_)
      if (e.texture && e.last_frame < frame && (!oldest || e.last_frame < oldest->last_frame))
        oldest = &e;
    if (!oldest) break;  // every kept texture is in this frame: keep them all
    oldest->texture.reset();
    --kept_;
  }
  for (auto& e : entries_)
    if (e.texture && e.last_frame == frame) e.texture->drop_levels_below(e.need - 2);
}

std::size_t TextureCache::bytes() const {
  std::size_t n = 0;
  for (const auto& e : entries_)
    if (e.texture) n += e.texture->bytes();
  return n;
}

}  // namespace dfg::sim
