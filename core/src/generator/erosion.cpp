// Droplet hydraulic erosion; see erosion.h for the source and the parallel scheme.
#include "generator/erosion.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

#include "generator/parallel.h"
#include "generator/random.h"
#include "generator/resample.h"

namespace krajina::generator {
namespace {

struct BrushCell {
  int dx, dy;
  float weight;
  std::ptrdiff_t offset;  // dy · width + dx, filled in by the eroder
};

// Weights fall off linearly with distance (max(0, r - d)) and sum to one.
std::vector<BrushCell> makeBrush(int radius) {
  std::vector<BrushCell> cells;
  float total = 0.0f;
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      const float weight = float(radius) - std::sqrt(float(dx * dx + dy * dy));
      if (weight > 0.0f) {
        cells.push_back({dx, dy, weight, 0});
        total += weight;
      }
    }
  }
  for (BrushCell& cell : cells) cell.weight /= total;
  return cells;
}

class DropletEroder {
 public:
  DropletEroder(std::span<float> heights, int width, int height, const DropletErosionParams& params)
      : h_(heights.data()), width_(width), height_(height), p_(params), brush_(makeBrush(params.radius)) {
    for (BrushCell& c : brush_) c.offset = std::ptrdiff_t(c.dy) * width_ + c.dx;
  }

  // Releases `count` droplets uniformly in [x0, x1) × [y0, y1) (cell coordinates).
  void runTile(SplitMix64& rng, int count, float x0, float x1, float y0, float y1) const {
    for (int d = 0; d < count; ++d) {
      const float x = x0 + rng.nextFloat01() * (x1 - x0);
      const float y = y0 + rng.nextFloat01() * (y1 - y0);
      if (inside(x, y)) runDroplet(x, y);  // float rounding can land a start exactly on the far edge
    }
  }

 private:
  struct Sample {
    float height, gx, gy;
  };

  // Bilinear height and gradient at (x, y); precondition 0 <= x < width-1, 0 <= y < height-1.
  Sample sample(float x, float y) const {
    const int ix = int(x), iy = int(y);
    const float fx = x - float(ix), fy = y - float(iy);
    const float* row = h_ + std::size_t(iy) * std::size_t(width_) + std::size_t(ix);
    const float h00 = row[0], h10 = row[1], h01 = row[width_], h11 = row[width_ + 1];
    return {(h00 * (1 - fx) + h10 * fx) * (1 - fy) + (h01 * (1 - fx) + h11 * fx) * fy,
            (h10 - h00) * (1 - fy) + (h11 - h01) * fy, (h01 - h00) * (1 - fx) + (h11 - h10) * fx};
  }

  float heightAt(float x, float y) const {
    const int ix = int(x), iy = int(y);
    const float fx = x - float(ix), fy = y - float(iy);
    const float* row = h_ + std::size_t(iy) * std::size_t(width_) + std::size_t(ix);
    return (row[0] * (1 - fx) + row[1] * fx) * (1 - fy) +
           (row[width_] * (1 - fx) + row[width_ + 1] * fx) * fy;
  }

  bool inside(float x, float y) const {
    return x >= 0.0f && y >= 0.0f && x < float(width_ - 1) && y < float(height_ - 1);
  }

  // Removes `amount` spread over the brush around node (cx, cy); returns what was removed.
  float erode(int cx, int cy, float amount) const {
    const int r = p_.radius;
    if (cx >= r && cy >= r && cx + r < width_ && cy + r < height_) {
      float* centre = h_ + std::size_t(cy) * std::size_t(width_) + std::size_t(cx);
      for (const BrushCell& c : brush_) centre[c.offset] -= amount * c.weight;
      return amount;
    }
    // Near the border the erosion fades to nothing on the outermost samples. Droplets leave the map there and
    // never deposit, so an eroded border would only steepen and draw more droplets: a runaway trench.
    float removed = 0.0f;
    const float fade = 1.0f / float(r);
    for (const BrushCell& c : brush_) {
      const int x = cx + c.dx, y = cy + c.dy;
      if (x < 0 || y < 0 || x >= width_ || y >= height_) continue;
      const int edge_distance = std::min(std::min(x, y), std::min(width_ - 1 - x, height_ - 1 - y));
      const float take = amount * c.weight * std::min(1.0f, float(edge_distance) * fade);
      h_[std::size_t(y) * std::size_t(width_) + std::size_t(x)] -= take;
      removed += take;
    }
    return removed;
  }

  void runDroplet(float x, float y) const {
    float dir_x = 0.0f, dir_y = 0.0f;
    float speed = 1.0f, water = 1.0f, sediment = 0.0f;
    for (int step = 0; step < p_.lifetime; ++step) {
      const int ix = int(x), iy = int(y);
      const float fx = x - float(ix), fy = y - float(iy);
      const Sample here = sample(x, y);

      dir_x = dir_x * p_.inertia - here.gx * (1.0f - p_.inertia);
      dir_y = dir_y * p_.inertia - here.gy * (1.0f - p_.inertia);
      const float length = std::sqrt(dir_x * dir_x + dir_y * dir_y);
      if (length < 1e-20f) break;  // a perfectly flat spot: nowhere to flow
      dir_x /= length;
      dir_y /= length;
      const float old_x = x, old_y = y;
      x += dir_x;
      y += dir_y;
      if (!inside(x, y)) break;  // left the map, carrying its sediment away

      const float drop = heightAt(x, y) - here.height;  // > 0: uphill
      const float capacity = std::max(-drop * speed * water * p_.capacity, p_.minCapacity);
      if (sediment > capacity || drop > 0.0f) {
        // Uphill: fill the pit behind the droplet, at most up to the new height, into the four samples
        // around it (Beyer). Otherwise drop a part of the excess, spread over the brush like the erosion:
        // Beyer's bilinear deposit here piles narrow levees along the paths where droplets leave the slopes.
        if (drop > 0.0f) {
          const float amount = std::min(drop, sediment);
          sediment -= amount;
          float* cell = h_ + std::size_t(iy) * std::size_t(width_) + std::size_t(ix);
          cell[0] += amount * (1 - fx) * (1 - fy);
          cell[1] += amount * fx * (1 - fy);
          cell[width_] += amount * (1 - fx) * fy;
          cell[width_ + 1] += amount * fx * fy;
        } else {
          const float amount = (sediment - capacity) * p_.depositRate;
          sediment += erode(int(old_x + 0.5f), int(old_y + 0.5f), -amount);
        }
      } else {
        // Never dig deeper than the drop, or the droplet would carve a pit it then flows back into.
        const float amount = std::min((capacity - sediment) * p_.erodeRate, -drop);
        sediment += erode(int(old_x + 0.5f), int(old_y + 0.5f), amount);
      }
      speed = std::sqrt(std::max(0.0f, speed * speed - drop * p_.gravity));
      water *= 1.0f - p_.evaporation;
    }
  }

  float* h_;
  int width_, height_;
  DropletErosionParams p_;
  std::vector<BrushCell> brush_;
};

}  // namespace

void erodeDroplets(std::span<float> heights, int width, int height, const DropletErosionParams& params,
                   std::uint64_t seed, int threads) {
  assert(width >= 2 && height >= 2 && heights.size() == std::size_t(width) * std::size_t(height));
  assert(params.radius >= 1 && params.lifetime >= 1 && params.rounds >= 1);
  const DropletEroder eroder(heights, width, height, params);

  // Droplets start in [0, width-1) × [0, height-1). A droplet moves one cell per step and touches cells up
  // to radius + 1 away, so tiles of one colour (2 tiles apart) never share a cell if a tile is wider than
  // twice that reach.
  const int reach = params.lifetime + params.radius + 2;
  const int min_tile = 2 * reach + 1;
  const int cells_x = width - 1, cells_y = height - 1;
  const int tiles_x = std::max(1, cells_x / min_tile), tiles_y = std::max(1, cells_y / min_tile);
  const auto edge = [](int index, int tiles, int cells) {
    return float(std::int64_t(index) * cells / tiles);
  };

  const double per_round = double(params.dropletsPerCell) / double(params.rounds);
  for (int round = 0; round < params.rounds; ++round) {
    for (int c = 0; c < 4; ++c) {
      const int colour = (c + round) % 4;  // no colour always goes first
      const int colour_x = colour & 1, colour_y = colour >> 1;
      const int count_x = (tiles_x - colour_x + 1) / 2, count_y = (tiles_y - colour_y + 1) / 2;
      parallelFor(count_x * count_y, threads, [&](int k) {
        const int tx = colour_x + 2 * (k % count_x), ty = colour_y + 2 * (k / count_x);
        const float x0 = edge(tx, tiles_x, cells_x), x1 = edge(tx + 1, tiles_x, cells_x);
        const float y0 = edge(ty, tiles_y, cells_y), y1 = edge(ty + 1, tiles_y, cells_y);
        const int count = int(std::lround(per_round * double(x1 - x0) * double(y1 - y0)));
        SplitMix64 rng(mixSeed(seed, std::uint64_t(round), std::uint64_t(ty) * std::uint64_t(tiles_x) + tx));
        eroder.runTile(rng, count, x0, x1, y0, y1);
      });
    }
  }
}

void erodeAtScale(std::span<float> heights_m, int width, int height, float spacing_m, int factor,
                  const DropletErosionParams& params, std::uint64_t seed, int threads) {
  assert(factor >= 1 && spacing_m > 0.0f);
  const float cell_m = spacing_m * float(factor);
  const float to_cells = 1.0f / cell_m;
  if (factor == 1) {
    for (float& h : heights_m) h *= to_cells;
    erodeDroplets(heights_m, width, height, params, seed, threads);
    for (float& h : heights_m) h *= cell_m;
    return;
  }

  // Coarse node (ci, cj) sits on fine sample (ci·factor, cj·factor), clamped to the map; its height is a
  // tent-filtered average of the fine samples around it (no aliasing of the fine detail into the coarse map).
  const int coarse_w = (width - 1 + factor - 1) / factor + 1;
  const int coarse_h = (height - 1 + factor - 1) / factor + 1;
  const auto fine = [&](int i, int j) {
    return heights_m[std::size_t(std::clamp(j, 0, height - 1)) * std::size_t(width) +
                     std::size_t(std::clamp(i, 0, width - 1))];
  };
  std::vector<float> coarse(std::size_t(coarse_w) * std::size_t(coarse_h));
  parallelFor(coarse_h, threads, [&](int cj) {
    for (int ci = 0; ci < coarse_w; ++ci) {
      const int x = std::min(ci * factor, width - 1), y = std::min(cj * factor, height - 1);
      float sum = 0.0f, total = 0.0f;
      for (int dy = -factor + 1; dy < factor; ++dy) {
        for (int dx = -factor + 1; dx < factor; ++dx) {
          const float w = float((factor - std::abs(dx)) * (factor - std::abs(dy)));
          sum += w * fine(x + dx, y + dy);
          total += w;
        }
      }
      coarse[std::size_t(cj) * std::size_t(coarse_w) + std::size_t(ci)] = sum / total * to_cells;
    }
  });

  std::vector<float> delta = coarse;
  erodeDroplets(coarse, coarse_w, coarse_h, params, seed, threads);
  for (std::size_t k = 0; k < delta.size(); ++k) delta[k] = (coarse[k] - delta[k]) * cell_m;

  const auto change = [&](int ci, int cj) {
    return delta[std::size_t(std::clamp(cj, 0, coarse_h - 1)) * std::size_t(coarse_w) +
                 std::size_t(std::clamp(ci, 0, coarse_w - 1))];
  };
  parallelFor(height, threads, [&](int j) {
    const int cj = j / factor;
    float wy[4];
    catmullRomWeights(float(j - cj * factor) / float(factor), wy);
    for (int i = 0; i < width; ++i) {
      const int ci = i / factor;
      float wx[4];
      catmullRomWeights(float(i - ci * factor) / float(factor), wx);
      float sum = 0.0f;
      for (int b = 0; b < 4; ++b) {
        const float row = wx[0] * change(ci - 1, cj + b - 1) + wx[1] * change(ci, cj + b - 1) +
                          wx[2] * change(ci + 1, cj + b - 1) + wx[3] * change(ci + 2, cj + b - 1);
        sum += wy[b] * row;
      }
      heights_m[std::size_t(j) * std::size_t(width) + std::size_t(i)] += sum;
    }
  });
}

}  // namespace krajina::generator
