"""A 3-D picture of the riser's shape and the vessel (matplotlib, imported only here).

The horizontal axes are in metres of displacement and the vertical axis in metres of
height above the seabed, so the few metres of sway of a 1000 m riser are visible.
"""

from __future__ import annotations

import numpy as np

__all__ = ["RiserRenderer"]


class RiserRenderer:
    """Draws frames of one riser on an off-screen (Agg) figure that it keeps between frames.

    Args:
        s: node coordinates [m], seabed to vessel.
        displacement_limit: half-width [m] of the horizontal axes at most; the axes start at
            12 m (a little more than the paper's 10 m initial offset) and widen with the motion.
        size: ``(width, height)`` of the frame in pixels.
    """

    def __init__(self, s: np.ndarray, displacement_limit: float, size: tuple[int, int] = (480, 480)) -> None:
        from riser_gym.extras import require

        require("render", what="render()")
        # the Agg canvas directly: no pyplot, no global backend change
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        self.s = np.asarray(s)
        self.displacement_limit = displacement_limit
        dpi = 80
        self.figure = Figure(figsize=(size[0] / dpi, size[1] / dpi), dpi=dpi)
        self.canvas = FigureCanvasAgg(self.figure)
        self.axes = self.figure.add_subplot(projection="3d")
        self.half_width = 12.0

    def draw(self, displacement: np.ndarray, time: float, force: np.ndarray | None = None) -> np.ndarray:
        """An ``(height, width, 3)`` uint8 frame of ``displacement`` ``(3, N + 1)`` [m] at ``time``."""
        p, q, r = np.asarray(displacement)
        height = self.s + r
        reach = float(np.nanmax(np.abs(displacement[:2]))) if np.isfinite(displacement).all() else 0.0
        self.half_width = min(max(self.half_width, 1.2 * reach), self.displacement_limit)
        ax = self.axes
        ax.clear()
        w = self.half_width
        top = self.s[-1]
        ax.set_xlim(-w, w)
        ax.set_ylim(-w, w)
        ax.set_zlim(0.0, 1.1 * top)
        ax.set_xlabel("p [m]")
        ax.set_ylabel("q [m]")
        ax.set_zlabel("height [m]")
        # seabed, rest line, riser and the vessel on its top end
        corners = np.array([-w, w])
        xx, yy = np.meshgrid(corners, corners)
        ax.plot_surface(xx, yy, np.zeros_like(xx), color="tan", alpha=0.3)
        ax.plot([0, 0], [0, 0], [0, top], color="grey", linestyle=":", linewidth=1)
        ax.plot(p, q, height, color="tab:blue", linewidth=2)
        ax.scatter([p[-1]], [q[-1]], [height[-1]], color="tab:red", s=160, marker="s", depthshade=False)
        if force is not None and np.any(force):
            scale = 0.3 * w / max(float(np.max(np.abs(force[:2]))), 1.0)
            ax.quiver(p[-1], q[-1], height[-1], force[0] * scale, force[1] * scale, 0.0, color="tab:green")
        ax.set_title(f"t = {time:6.1f} s   top ({p[-1]:+.2f}, {q[-1]:+.2f}, {r[-1]:+.2f}) m")
        self.canvas.draw()
        frame = np.asarray(self.canvas.buffer_rgba())[..., :3]
        return frame.copy()

    def close(self) -> None:
        self.figure.clear()
