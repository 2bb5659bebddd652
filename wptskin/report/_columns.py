"""Sharing a wide table's columns out into blocks that each repeat the row labels.

The HTML page (:mod:`~wptskin.report.html`) and the PDF (:mod:`~wptskin.report.pdf`) both
split a table too wide for an A4 page this way, by characters.
"""

from __future__ import annotations

from collections.abc import Sequence

__all__ = ["column_blocks"]


def column_blocks(widths: Sequence[int], limit: int, gap: int = 2,
                   max_columns: int | None = None) -> list[list[int]]:
    """The columns of a table in blocks that each start with column 0 (the row labels).

    A block holds at most ``max_columns`` columns whose widths, with ``gap`` between
    them, add up to at most ``limit`` (a block always holds one column beside the
    labels, however wide). The fewest blocks are used, with the columns shared out as
    evenly as they allow.

    >>> column_blocks([5, 3, 3, 3, 3, 3], limit=40, max_columns=4)
    [[0, 1, 2, 3], [0, 4, 5]]
    >>> column_blocks([5, 3, 3, 3, 3, 3, 3], limit=40, max_columns=5)
    [[0, 1, 2, 3], [0, 4, 5, 6]]
    >>> column_blocks([5, 30, 30, 3], limit=45)
    [[0, 1], [0, 2, 3]]
    """
    n = len(widths)

    def fill(per_block: int) -> list[list[int]]:
        blocks, block, used = [], [0], widths[0]
        for i in range(1, n):
            if len(block) > 1 and (used + gap + widths[i] > limit or len(block) >= per_block):
                blocks.append(block)
                block, used = [0], widths[0]
            block.append(i)
            used += gap + widths[i]
        blocks.append(block)
        return blocks

    if n <= 2:
        return [list(range(n))]
    blocks = fill(max_columns or n)
    if len(blocks) > 1:
        even = fill(1 + -(-(n - 1) // len(blocks)))  # ceil((n - 1) / blocks) besides labels
        if len(even) == len(blocks):
            blocks = even
    return blocks
