"""The residue engine for a vehicle with networks: :class:`NetworkResidueEvaluator`."""

from __future__ import annotations
import numpy as np
from .residue import _UNSEEN_TOL, ResidueEvaluator

__all__ = ['NetworkResidueEvaluator']


class NetworkResidueEvaluator(ResidueEvaluator):
    """The residue engine for a vehicle with networks (:mod:`railride.analysis.batched._networks`).

    The model's symmetry blocks (of ``M``, ``K`` and ``C``, no mass
    normalisation), and per block a batched descriptor realization and one
    eigendecomposition per design (a block no design changes: once); no
    rigid-body deflation (a marginal pole a design's output sees sends it to
    the grid engine). Otherwise :class:`ResidueEvaluator`, with its fallback
    to the grid engine. Built by :class:`ResponseEvaluator` for a network
    model where the residue engine applies.
    """

    def _block_parts(self):
        if getattr(self, "_parts_cache", None) is None:
            from ._networks import block_parts

            self._parts_cache, self._partitions = block_parts(self)
        return self._parts_cache

    def _state_count(self, seen):
        self._block_parts()
        return sum(self._partitions[b].n_states for b in seen)

    def _constant_blocks(self):
        if getattr(self, "_constant_cache", None) is None:
            parts = self._block_parts()
            const = np.ones(len(parts), dtype=bool)
            for p in range(len(parts[0])):                       # with M (a named inertance may vary)
                mags = [float(np.abs(c[p][1]).max()) if c[p][1].size else 0.0 for c in parts]
                const &= np.array(mags) <= _UNSEEN_TOL * max(max(mags), 1e-300)
            self._constant_cache = [b for b in range(len(parts)) if const[b]]
        return self._constant_cache

    def _modes_of_block(self, theta, b):
        from ._networks import block_modes

        return [block_modes(self, theta, b)]
