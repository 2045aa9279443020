"""Vehicle models: quarter car with inerter layouts and controllers, roads, metrics,
exact answers and Pareto fronts."""
