string name                   # controller that exports the reference interfaces
string[] reference_interfaces # the references it exports
