# The demo cloth and fluid simulators behind `mstamp simulate`.
add_library(mstamp_sim STATIC
    cloth_solver.cpp
    collider_mesh.cpp
    collider_motion.cpp
    colliders.cpp
    fluid_solver.cpp
    garment.cpp
    neighbour_grid.cpp
    sim_config.cpp
    simulation.cpp
)
target_include_directories(mstamp_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mstamp_sim
    PUBLIC mstamp_core glm::glm
    PRIVATE mstamp_warnings TBB::tbb nlohmann_json::nlohmann_json)
