//! Associative memory over bit vectors: Hopfield networks (Hebbian, Storkey, pseudo-inverse), a dense
//! associative memory, pattern codebooks and the rotation-aware recognizer. Sees bits, never images.
