#!/bin/sh
# Regenerates DejaVuSans-subset.ttf, the one font the report embeds (include_bytes!), from
# Debian's fonts-dejavu-core (DejaVu Sans 2.37). The subset keeps Latin-1, Greek and the few
# symbols figure labels use (×, ε, ∞, ≤, –, sub/superscript digits) and drops hinting, which
# ab_glyph ignores: ~37 KB instead of 760 KB in the binary. It keeps the outline of .notdef (a
# box), which ab_glyph draws for every character outside the subset: a title or phase name in
# another script shows one box per character instead of vanishing.
# Needs fonttools (pip install fonttools; 4.69.1 was used).
set -e
cd "$(dirname "$0")"
pyftsubset /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf \
  --unicodes="U+0020-007E,U+00A0-00FF,U+0391-03A9,U+03B1-03C9,U+2009,U+2013,U+2014,U+2018-201D,U+2026,U+2070-2079,U+2080-2089,U+2190-2193,U+2212,U+221E,U+2248,U+2264,U+2265" \
  --notdef-outline --no-hinting --layout-features='kern' \
  --output-file=DejaVuSans-subset.ttf
