"""The behaviour the YAML names: crossing patterns, Drive Safe controllers, the Mapper."""
