//! Marker detection: grayscale frame → quads → homography → decoded cell bits.
//! Knows nothing of video or drones.
