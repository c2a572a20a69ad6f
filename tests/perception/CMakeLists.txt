# Perception and training tests (issue 5).
