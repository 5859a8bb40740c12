"""The wind fix: fluid forces on grains and the wind profile with grain feedback."""
