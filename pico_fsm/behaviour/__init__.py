"""The behaviour named in the YAML: crossing patterns, Drive Safe controllers, Decision Making, the Mapper."""
