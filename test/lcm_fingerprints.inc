{"placeholder", 0},
