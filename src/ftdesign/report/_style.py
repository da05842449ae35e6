"""The stylesheet of report.html (inlined, so the page stays one self-contained file)."""

CSS = """
:root {
  --text: #1f2933; --muted: #5b6673; --line: #d8dee4; --soft: #f6f8fa; --accent: #2457a6;
  --pass: #1a7f37; --pass-bg: #dafbe1; --fail: #b42318; --fail-bg: #ffebe9;
  --warn: #8a5a00; --warn-bg: #fff4d6; --idle: #6e7781; --idle-bg: #eef1f4;
}
* { box-sizing: border-box; }
html { scroll-behavior: smooth; }
body { margin: 0; color: var(--text); background: #fff; line-height: 1.5;
       font: 15px/1.5 system-ui, -apple-system, "Segoe UI", Roboto, "Noto Sans", sans-serif; }
main { max-width: 1180px; margin: 0 auto; padding: 0 24px 48px; }
a { color: var(--accent); text-decoration: none; } a:hover { text-decoration: underline; }
code, .mono { font-family: ui-monospace, "SFMono-Regular", "DejaVu Sans Mono", Menlo,
              Consolas, monospace; font-size: 0.88em; }
code { background: var(--soft); border: 1px solid var(--line); border-radius: 4px;
       padding: 0 4px; }
header.hero { background: linear-gradient(180deg, #f3f6fb 0%, #ffffff 100%);
              border-bottom: 1px solid var(--line); margin-bottom: 8px; }
header.hero .inner { max-width: 1180px; margin: 0 auto; padding: 28px 24px 22px; }
.kicker { text-transform: uppercase; letter-spacing: 0.08em; font-size: 12px;
          color: var(--muted); font-weight: 600; }
h1 { font-size: 26px; line-height: 1.25; margin: 6px 0 6px; }
h2 { font-size: 21px; margin: 40px 0 10px; padding-bottom: 6px;
     border-bottom: 2px solid var(--line); display: flex; align-items: baseline; gap: 12px;
     flex-wrap: wrap; }
h3 { font-size: 16px; margin: 22px 0 8px; }
.cite { color: var(--muted); margin: 0 0 16px; }
.verdict { display: inline-block; font-weight: 650; font-size: 16px; padding: 8px 14px;
           border-radius: 8px; margin: 4px 0 16px; }
.verdict.pass { background: var(--pass-bg); color: var(--pass); border: 1px solid #aceebb; }
.verdict.fail { background: var(--fail-bg); color: var(--fail); border: 1px solid #ffcecb; }
.stats { display: grid; grid-template-columns: repeat(auto-fit, minmax(150px, 1fr));
         gap: 10px; margin: 0; }
.stat { background: #fff; border: 1px solid var(--line); border-radius: 8px;
        padding: 8px 12px; }
.stat dt { font-size: 12px; color: var(--muted); text-transform: uppercase;
           letter-spacing: 0.05em; }
.stat dd { margin: 2px 0 0; font-size: 19px; font-weight: 650; }
.stat.bad dd { color: var(--fail); }
nav.toc { font-size: 14px; margin: 14px 0 0; color: var(--muted); }
nav.toc a { margin-right: 14px; white-space: nowrap; }
.callout { border-radius: 8px; padding: 12px 16px; margin: 18px 0; }
.callout.fail { background: var(--fail-bg); border: 1px solid #ffcecb; }
.callout.warn { background: var(--warn-bg); border: 1px solid #f5d48a; color: var(--warn); }
.callout h3 { margin: 0 0 6px; color: var(--fail); }
.callout ul { margin: 4px 0 0; padding-left: 20px; }
.note { color: var(--muted); font-size: 14px; margin: 4px 0 10px; }
.table-wrap { overflow-x: auto; border: 1px solid var(--line); border-radius: 8px; }
/* fixed-layout tables never overflow: let their header stick to the top of the window */
.table-wrap.sticky { overflow: visible; }
table { border-collapse: collapse; width: 100%; font-size: 13.5px; }
th, td { padding: 6px 9px; text-align: left; vertical-align: top;
         border-bottom: 1px solid var(--line); overflow-wrap: anywhere; }
thead th { background: var(--soft); font-weight: 650; position: sticky; top: 0; z-index: 1;
           white-space: nowrap; }
tbody tr:nth-child(even) td { background: #fbfcfd; }
tbody tr:last-child td { border-bottom: none; }
td.num, td.gap { font-family: ui-monospace, "DejaVu Sans Mono", Menlo, Consolas, monospace;
                 font-size: 12.5px; }
td.idx { color: var(--muted); white-space: nowrap; }
td.sec, td.gap, #coverage-table td.where { white-space: nowrap; }
table.rows { table-layout: fixed; }
table.rows td, table.rows th { overflow-wrap: break-word; }
tr.fail td { background: var(--fail-bg) !important; }
tr.fail td:first-child { box-shadow: inset 4px 0 0 var(--fail); }
tr.fail td.gap { color: var(--fail); font-weight: 700; }
.pill { display: inline-block; font-size: 12px; font-weight: 700; padding: 1px 9px;
        border-radius: 999px; white-space: nowrap; letter-spacing: 0.02em; }
.pill.pass { background: var(--pass-bg); color: var(--pass); }
.pill.fail { background: var(--fail); color: #fff; }
.pill.idle { background: var(--idle-bg); color: var(--idle); }
.pill.warn { background: var(--warn-bg); color: var(--warn); }
h2 .secid { color: var(--accent); font-variant-numeric: tabular-nums; }
h2 .meta { font-size: 13px; font-weight: 500; color: var(--muted); margin-left: auto; }
section.paper > p, section.paper > ul { max-width: 880px; }
.figures { display: grid; grid-template-columns: 1fr; gap: 22px; margin: 18px 0; }
figure { margin: 0; border: 1px solid var(--line); border-radius: 8px; padding: 12px;
         background: #fff; }
figure img { display: block; max-width: 100%; height: auto; margin: 0 auto; }
figcaption { font-size: 14px; color: var(--muted); margin-top: 8px; }
figcaption b { color: var(--text); }
figure ul.warnings { margin: 8px 0 0; padding: 6px 10px 6px 26px; background: var(--warn-bg);
                     color: var(--warn); border-radius: 6px; font-size: 13px; }
pre.trace { background: #1f2328; color: #f0f3f6; padding: 12px; border-radius: 8px;
            overflow-x: auto; font-size: 12px; }
details { margin: 12px 0; } summary { cursor: pointer; color: var(--muted); }
table.kv { width: auto; min-width: 50%; }
table.kv th { white-space: nowrap; color: var(--muted); font-weight: 600;
              background: var(--soft); width: 1%; }
footer { color: var(--muted); font-size: 13px; border-top: 1px solid var(--line);
         margin-top: 40px; padding-top: 12px; }
@media print { thead th { position: static; } figure { break-inside: avoid; } }
"""
