"""Both frames through the 45 degree roll step, plotted with matplotlib.

    python python/examples/roll45.py [out.png]

Prints each frame's maximum roll, pitch and yaw (the summary) and saves the figure
(default roll45.png). Without matplotlib it prints the numbers and says so.
"""

import sys

import quadspec


def main(out: str = "roll45.png") -> None:
    runs = {frame: quadspec.simulate(frame=frame, scenario="roll45") for frame in ("plus", "cross")}
    for frame, r in runs.items():
        s = r.summary
        print(
            f"{frame:5s}: max |roll| {s['max_abs_roll_deg']:.4f} deg, "
            f"max |pitch| {s['max_abs_pitch_deg']:.4f} deg, max |yaw| {s['max_abs_yaw_deg']:.4f} deg, "
            f"max |Omega_r| {s['max_abs_omega_r']:.4f} rad/s"
        )
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no figure (pip install matplotlib)")
        return
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(7, 7))
    for ax, name in zip(axes, ["roll_deg", "pitch_deg", "yaw_deg"]):
        for frame, r in runs.items():
            ax.plot(r.t, r[name], label=frame)
        ax.set_ylabel(name.replace("_deg", " (deg)"))
        ax.grid(True, alpha=0.3)
    axes[0].legend()
    axes[-1].set_xlabel("t (s)")
    fig.suptitle("45° roll step, same PID on both frames (paper model)")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main(*sys.argv[1:2])
