//! Video ingest: Annex-B H.264 from UDP datagrams or files, reassembled and decoded to grayscale frames.
