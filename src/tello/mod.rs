//! The Tello SDK 2.0: typed commands, the UDP client, state telemetry, and a simulator on loopback.
