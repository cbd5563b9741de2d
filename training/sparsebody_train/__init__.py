"""Training for sparsebody: motion prior, sparse motion encoder, LSTM sequence model and
the learnt baselines, on features exported by the C++ `sparsebody dataset` command."""
