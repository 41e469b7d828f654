# The renderer (GL through libepoxy, no window): filled in by the rendering issue.
