# eval/: scoring against truth, studies and the command line. May use sim/
# and core/; never re-implements what core/ does.
add_subdirectory(json_file)
add_subdirectory(stats)
add_subdirectory(metrics)
add_subdirectory(plan_scores)
add_subdirectory(texture_stats)
add_subdirectory(fusion_keys)
add_subdirectory(study)
add_subdirectory(report)
add_subdirectory(viewer)
add_subdirectory(cli)
