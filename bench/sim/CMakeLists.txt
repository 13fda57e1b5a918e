# One control period of the simulated plant (docs/simulation.md, "Cost").
hybridarm_add_bench(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE hybridarm_device_sim)
