"""``srwnn reproduce``: the run, and the rendering of its report."""
