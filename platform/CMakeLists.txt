# Host.
