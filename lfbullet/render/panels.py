"""Several pictures side by side with captions, like the papers' OPSO | GPSO | DPSO figures."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from lfbullet.render import style

CAPTION_PX = 40


def side_by_side(
    images: Sequence[np.ndarray],
    captions: Sequence[str],
    gap_px: int = 16,
    title: str = "",
) -> np.ndarray:
    """One RGB image: ``images`` left to right, each under its caption, on white.

    Images of different heights are top-aligned; an optional ``title`` runs across the top.
    Captions and the title shrink to fit their width.
    """
    if len(images) != len(captions) or not images:
        raise ValueError(f"need one caption per image, got {len(images)} and {len(captions)}")
    top = CAPTION_PX + (CAPTION_PX if title else 0)
    height = top + max(im.shape[0] for im in images)
    width = sum(im.shape[1] for im in images) + gap_px * (len(images) + 1)
    out = np.full((height, width, 3), 255, np.uint8)
    if title:
        scale = style.fit_scale(title, width - 2 * gap_px, 0.8, 2)
        style.text(out, title, (gap_px, CAPTION_PX - 12), scale, thickness=2)
    x = gap_px
    for image, caption in zip(images, captions, strict=True):
        h, w = image.shape[:2]
        out[top : top + h, x : x + w] = image
        scale = style.fit_scale(caption, w + gap_px, 0.7, 2)
        tw, _ = style.text_size(caption, scale, 2)
        style.text(out, caption, (max(0, x + (w - tw) // 2), top - 12), scale, thickness=2)
        x += w + gap_px
    return out
