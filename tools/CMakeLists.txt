add_subdirectory(sim)

add_executable(mstamp
    main.cpp
    args.cpp
    cmd_cluster.cpp
    brush_models.cpp
    cmd_diff.cpp
    cmd_export.cpp
    cmd_farm.cpp
    cmd_info.cpp
    cmd_make_brushes.cpp
    cmd_pose.cpp
    cmd_render.cpp
    cmd_report.cpp
    report_html.cpp
    cmd_simulate.cpp
    cmd_stamps.cpp
    cmd_turntable.cpp
    farm_plan.cpp
    scene_input.cpp
    slurm.cpp
)
target_link_libraries(mstamp PRIVATE mstamp_scenes mstamp_render mstamp_stamps mstamp_sim mstamp_core mstamp_warnings TBB::tbb)

# .vdb frames are read through OpenVDB's module (core/io/vdb_backend.h).
add_dependencies(mstamp mstamp_vdb)
