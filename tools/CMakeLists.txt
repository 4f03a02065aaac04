add_executable(mstamp
    main.cpp
    args.cpp
    cmd_diff.cpp
    cmd_info.cpp
)
target_link_libraries(mstamp PRIVATE mstamp_core mstamp_render mstamp_warnings TBB::tbb)
