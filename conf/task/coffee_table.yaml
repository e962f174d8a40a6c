# CT (paper Table 1, Office 2): direct path 26.2 m. Starts in the garden; the lounge's coffee table
# can be seen through its glass wall from the garden but is reached only from inside.
name: coffee_table
scene: office2
query: find the coffee table
target: coffee table
start: {x: 54.95, y: 6.65, z: 0.0, yaw: 3.1416}
labels: [coffee table, sofa, armchair, tv]
success_radius_m: 1.0
