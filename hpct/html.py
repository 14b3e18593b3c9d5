"""Self-contained HTML pages (``hpct run --report``, ``hpct results --report``): escaping,
the page around a body (its style, a policy that forbids every fetch) and the command line
a page shows to reproduce a run."""

from __future__ import annotations

import html
import shlex
from collections.abc import Sequence


def esc(value: object) -> str:
    return html.escape(str(value), quote=True)


def reproduce_command(config: str, overrides: Sequence[str], seed: int) -> str:
    """``hpct run CONFIG --seed S --set ...``, quoted for a shell."""
    parts = ["hpct", "run", config, "--seed", str(seed)]
    for o in overrides:
        parts += ["--set", o]
    return shlex.join(parts)


CSS = """
body{font:14px/1.45 system-ui,-apple-system,"Segoe UI",Helvetica,Arial,sans-serif;
  margin:0 auto;max-width:1200px;padding:0 18px 40px;color:#1d232b;background:#fff}
h1{font-size:24px;margin:18px 0 4px}
h2{font-size:17px;border-bottom:1px solid #dde3ea;padding-bottom:3px;margin-top:26px}
.desc{max-width:900px}
.meta,.note,footer{color:#5b6675}
pre{background:#f5f7fa;padding:8px 10px;border-radius:4px;overflow-x:auto;font-size:12.5px}
table{border-collapse:collapse;margin:6px 0 12px;font-size:13px}
caption{text-align:left;font-weight:600;padding:2px 0}
th,td{padding:3px 9px;border-bottom:1px solid #e6eaef;text-align:left}
td{font-variant-numeric:tabular-nums}
.cols{display:flex;gap:40px;flex-wrap:wrap;align-items:flex-start}
.badge{font-size:13px;padding:2px 8px;border-radius:10px;vertical-align:middle}
.pass .mark,.badge.pass{color:#fff;background:#2e7d32}
.fail .mark,.badge.fail{color:#fff;background:#c62828}
.mark{font-weight:600;text-align:center;border-radius:3px}
.diagram{overflow:auto;max-height:90vh;border:1px solid #e6eaef;padding:6px}
.diagram.fit svg{max-width:100%;height:auto}
.video{max-width:100%;border:1px solid #e6eaef}
.panel{display:inline-block;margin:2px 6px 8px 0;vertical-align:top}
.panel svg{display:block}
.lvl{margin:8px 0 2px;font-weight:600}
.legend span{cursor:pointer;margin-right:10px;font-size:12px}
.legend span.off{opacity:.35}
figure{margin:8px 0}
figure img{max-width:560px;width:100%}
"""

def page(title: str, body: str, script: str = "") -> str:
    # the policy forbids every fetch: the page cannot reach the network even by mistake
    policy = ("default-src 'none'; img-src data:; media-src data:; style-src 'unsafe-inline';"
              " script-src 'unsafe-inline'")
    js = f"<script>{script}</script>" if script else ""
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            f'<meta http-equiv="Content-Security-Policy" content="{policy}">'
            f'<meta name="viewport" content="width=device-width, initial-scale=1">'
            f"<title>{esc(title)}</title><style>{CSS}</style></head>\n<body>{body}{js}"
            "</body></html>\n")
