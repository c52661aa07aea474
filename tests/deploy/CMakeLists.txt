# The deployment description and the Cyclone profiles etde-deploy makes from it.
find_package(tinyxml2 REQUIRED)
etde_add_test(test_deploy SOURCES deploy_test.cc LIBS etde_deploy yaml-cpp tinyxml2::tinyxml2
              LABELS deploy)
