"""Design-space sweeps: vectorised batch kernels, sweep specs, chunked resumable runs, Dask."""
