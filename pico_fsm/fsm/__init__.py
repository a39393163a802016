"""YAML machines interpreted by transitions: loading, validation, registries, building, diagrams."""
