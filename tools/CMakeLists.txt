add_subdirectory(sim)

add_executable(mstamp
    main.cpp
    args.cpp
    cmd_info.cpp
    cmd_simulate.cpp
)
target_link_libraries(mstamp PRIVATE mstamp_core mstamp_sim mstamp_warnings TBB::tbb)
