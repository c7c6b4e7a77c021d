"""Figures, one module per topic.  Every function takes ``ax=`` (or returns a new Figure) and
draws only from a result object: no computation here, no pyplot global state."""
