"""Analysis of what the decks write: readers, seed averages, published-curve
comparison, the paper's claims, reports and figures. Run its tools as modules
from the repository root (or anywhere after `. build/env.sh`), e.g.
`python -m analysis.report results/fric`."""
