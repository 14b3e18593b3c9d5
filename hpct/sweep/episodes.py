"""A sweep of one config over seeds read as episodes (an env's, or any plant's): each
claim's share of the episodes and the distribution of the return, as a rich table for the
terminal and as HTML for ``hpct results --report``."""

from __future__ import annotations

import math
from typing import Any

from hpct.html import esc
from hpct.sweep.metric_path import lookup
from hpct.sweep.store import RunRow


def _num(v: float) -> str:
    return f"{v:.4g}" if math.isfinite(v) else str(v)


def _value(row: RunRow, key: str) -> Any:
    try:
        return lookup(row.metrics or {}, key)
    except KeyError:
        return None


def png_data(fig: Any) -> str:
    import base64
    import io

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    return base64.b64encode(buf.getvalue()).decode()


def episodes(plan: dict[str, Any], rows: list[RunRow]) -> dict[str, Any] | None:
    """A sweep of the config as it is over seeds (no axes), read as episodes: for each
    claim of its ``expect:``, on how many of the planned episodes it held (a failed or
    missing run meets none), and the distribution of the plant's ``return`` over the
    finished ones. None for a sweep with axes."""
    if plan["axes"]:
        return None
    by_id = {r.run_id: r for r in rows}
    planned = [by_id.get(run_id) for run_id, *_ in plan["runs"]]
    done = [r for r in planned if r is not None and r.status == "ok" and r.metrics]
    claims: list[dict[str, Any]] = []
    for r in done:
        assert r.metrics is not None
        for i, e in enumerate(r.metrics.get("expectations") or []):
            if i == len(claims):
                claims.append({"claim": e.get("claim") or e.get("metric"), "held": 0})
            claims[i]["held"] += bool(e.get("passed"))
    held_all = sum(bool(r.metrics and r.metrics.get("passed")) for r in done)
    returns = [float(v) for v in (_value(r, "plant.return") for r in done)
               if isinstance(v, int | float) and not isinstance(v, bool)]
    return {"episodes": len(planned), "finished": len(done), "claims": claims,
            "all_claims": held_all, "return": _distribution(returns),
            "worst": worst_draw(plan, planned, len(claims))}


def worst_draw(plan: dict[str, Any], planned: list[RunRow | None],
               n_claims: int) -> dict[str, Any] | None:
    """The episode that held the fewest claims (a failed or missing run: none; the first
    seed of a tie): its seed, the claims it failed and what its plant drew
    (``plant.randomised``). None when every episode held every claim."""
    worst: tuple[int, int, RunRow | None] | None = None
    for (_, _, _, seed), r in zip(plan["runs"], planned, strict=True):
        ok = r is not None and r.status == "ok" and bool(r.metrics)
        claims = (r.metrics or {}).get("expectations") or [] if r is not None else []
        held = sum(bool(e.get("passed")) for e in claims) if ok else 0
        if (held < n_claims or not ok) and (worst is None or held < worst[0]):
            worst = (held, seed, r)
    if worst is None:
        return None
    held, seed, r = worst
    metrics = (r.metrics or {}) if r is not None else {}
    failed = list(dict.fromkeys(e.get("metric") for e in metrics.get("expectations") or []
                                if not e.get("passed")))
    drawn = _value(r, "plant.randomised") if r is not None else None
    return {"seed": seed, "held": held, "claims": n_claims,
            "status": None if r is None else (r.run_status or r.status),
            "failed": failed, "randomised": drawn if isinstance(drawn, dict) else None}


def _drawn(values: dict[str, Any]) -> str:
    """The drawn values in a line: numbers, and a list's range."""
    parts = []
    for k, v in values.items():
        if isinstance(v, list) and v:
            parts.append(f"{k} {min(v):.3g}..{max(v):.3g}")
        elif isinstance(v, int | float) and not isinstance(v, bool):
            parts.append(f"{k} {v:.3g}")
    return ", ".join(parts)


def _distribution(xs: list[float]) -> dict[str, Any] | None:
    """mean, worst (min), best, sample std and the 5/25/50/75 % quantiles of ``xs``."""
    if not xs:
        return None
    import numpy as np

    a = np.asarray(xs, dtype=float)
    q = np.quantile(a, [0.05, 0.25, 0.5, 0.75])
    return {"n": int(a.size), "mean": float(a.mean()), "worst": float(a.min()),
            "best": float(a.max()), "std": float(a.std(ddof=1)) if a.size > 1 else 0.0,
            "q05": float(q[0]), "q25": float(q[1]), "median": float(q[2]),
            "q75": float(q[3]), "values": [float(x) for x in a]}


def render_episodes(found: dict[str, Any]) -> Any:
    """The episodes as a rich Table: each claim's count and fraction, then the return."""
    from rich.table import Table

    n = found["episodes"]
    table = Table(title=f"{n} episodes ({found['finished']} finished)", title_justify="left")
    table.add_column("claim")
    table.add_column("episodes", justify="right")
    table.add_column("fraction", justify="right")
    for c in [*found["claims"], {"claim": "every claim", "held": found["all_claims"]}]:
        table.add_row(str(c["claim"]), f"{c['held']}/{n}", f"{c['held'] / n:.0%}" if n else "—")
    ret = found["return"]
    if ret is not None:
        table.add_row("return: mean / worst / best", "",
                      f"{_num(ret['mean'])} / {_num(ret['worst'])} / {_num(ret['best'])}")
        table.add_row("return: std / 5 % / median", "",
                      f"{_num(ret['std'])} / {_num(ret['q05'])} / {_num(ret['median'])}")
    worst = found.get("worst")
    if worst is not None:
        table.add_row(f"worst draw: seed {worst['seed']} ({worst['status']})",
                      f"{worst['held']}/{worst['claims']}", "claims held")
        if worst["failed"]:
            table.add_row("  failed: " + ", ".join(map(str, worst["failed"])), "", "")
        if worst["randomised"]:
            table.add_row("  drew: " + _drawn(worst["randomised"]), "", "")
    return table


def episodes_html(found: dict[str, Any] | None) -> str:
    """A sweep of episodes: each claim's share of them and the return's distribution."""
    if found is None:
        return ""
    n = found["episodes"]
    rows = "".join(f"<tr><td>{esc(c['claim'])}</td><td>{c['held']}/{n}</td>"
                   f"<td>{c['held'] / n:.0%}</td></tr>" if n else ""
                   for c in [*found["claims"],
                             {"claim": "every claim", "held": found["all_claims"]}])
    ret = found["return"]
    figure = ""
    if ret is not None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6.4, 3.2), constrained_layout=True)
        ax.hist(ret["values"], bins=min(30, max(5, ret["n"] // 3)), color="#4c72b0")
        ax.axvline(ret["mean"], color="black", lw=1, label=f"mean {ret['mean']:.4g}")
        ax.axvline(ret["worst"], color="red", lw=1, ls="--", label=f"worst {ret['worst']:.4g}")
        ax.set_xlabel("return")
        ax.set_ylabel("episodes")
        ax.legend(fontsize=8)
        data = png_data(fig)
        plt.close(fig)
        figure = (f'<figure><img alt="return" src="data:image/png;base64,{data}"><figcaption>'
                  f"return over {ret['n']} episodes: mean {ret['mean']:.4g}, worst "
                  f"{ret['worst']:.4g}, std {ret['std']:.4g}, 5 % {ret['q05']:.4g}, median "
                  f"{ret['median']:.4g}</figcaption></figure>")
    worst = found.get("worst")
    if worst is not None:
        drew = _drawn(worst["randomised"]) if worst["randomised"] else ""
        rows += (f"<tr><td>worst draw: seed {worst['seed']} ({esc(str(worst['status']))})"
                 f"<br>failed: {esc(', '.join(map(str, worst['failed'])))}"
                 f"{'<br>drew: ' + esc(drew) if drew else ''}</td>"
                 f"<td>{worst['held']}/{worst['claims']}</td><td>claims held</td></tr>")
    return (f"\n<section><h2>Episodes ({n}, {found['finished']} finished)</h2>"
            f"<table class=grid id=episodes><tr><th>claim</th><th>episodes</th>"
            f"<th>fraction</th></tr>{rows}</table>{figure}</section>")
