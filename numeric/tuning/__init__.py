"""Design by search: CMA-ES over a design's gains, the compiled batch kernel, Dask."""
