#include "shield/block_structure.h"

#include <map>
#include <numeric>
#include <stdexcept>
#include <string>

namespace skyshield::shield {
namespace {

class UnionFind {
 public:
  explicit UnionFind(int n) : parent_(static_cast<size_t>(n)) { std::iota(parent_.begin(), parent_.end(), 0); }
  int Find(int i) {
    while (parent_[static_cast<size_t>(i)] != i) {
      parent_[static_cast<size_t>(i)] = parent_[static_cast<size_t>(parent_[static_cast<size_t>(i)])];
      i = parent_[static_cast<size_t>(i)];
    }
    return i;
  }
  void Unite(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a != b) parent_[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
  }

 private:
  std::vector<int> parent_;
};

}  // namespace

std::vector<StateBlock> DecoupledStateBlocks(const Eigen::Ref<const Eigen::MatrixXd>& A_d,
                                             const Eigen::Ref<const Eigen::MatrixXd>& B_d) {
  const int n = static_cast<int>(A_d.rows());
  if (A_d.cols() != n || B_d.rows() != n) {
    throw std::invalid_argument("DecoupledStateBlocks: A_d must be square and B_d must have its rows, got A_d " +
                                std::to_string(A_d.rows()) + "x" + std::to_string(A_d.cols()) + ", B_d " +
                                std::to_string(B_d.rows()) + "x" + std::to_string(B_d.cols()));
  }
  UnionFind sets(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i != j && A_d(i, j) != 0.0) sets.Unite(i, j);
    }
  }
  std::vector<int> first_row_of_input(static_cast<size_t>(B_d.cols()), -1);
  for (int c = 0; c < B_d.cols(); ++c) {
    for (int i = 0; i < n; ++i) {
      if (B_d(i, c) == 0.0) continue;
      int& first = first_row_of_input[static_cast<size_t>(c)];
      if (first < 0) {
        first = i;
      } else {
        sets.Unite(first, i);
      }
    }
  }
  std::map<int, StateBlock> by_root;  // ordered by smallest coordinate, since roots are minima.
  for (int i = 0; i < n; ++i) by_root[sets.Find(i)].states.push_back(i);
  for (int c = 0; c < B_d.cols(); ++c) {
    const int first = first_row_of_input[static_cast<size_t>(c)];
    if (first >= 0) by_root[sets.Find(first)].inputs.push_back(c);
  }
  std::vector<StateBlock> blocks;
  blocks.reserve(by_root.size());
  for (auto& [root, block] : by_root) blocks.push_back(std::move(block));
  return blocks;
}

}  // namespace skyshield::shield
