//! latcon-lattice: the spring-lattice model.
